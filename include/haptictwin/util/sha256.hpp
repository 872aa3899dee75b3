// SHA-256 (FIPS 180-4) of a file or a string, as lower-case hex: the batch sidecars record which
// exact model file a trajectory came from. Computed by OpenSSL's libcrypto (EVP); this header
// keeps OpenSSL out of the library's public interface.
#pragma once

#include <cstdint>
#include <memory>
#include <streambuf>
#include <string>
#include <vector>

namespace haptictwin {

/// Incremental SHA-256: a file is hashed in chunks, so its size never has to fit in memory.
class Sha256 {
 public:
  /// Throws std::runtime_error when libcrypto cannot set up SHA-256.
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const char* data, std::size_t size);
  /// The digest as 64 lower-case hex digits; the object is spent after it.
  std::string finishHex();

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

/// An input stream buffer over `source` that hashes every byte it hands on, so that a file's
/// recorded sha256 is of the very bytes a reader parsed (one open, one read), not of a second
/// read that may see another file.
class HashingInput : public std::streambuf {
 public:
  explicit HashingInput(std::streambuf& source);
  /// Reads what is left of `source` (hashing it too), then returns the digest of all of it.
  std::string finishHex();

 protected:
  int_type underflow() override;

 private:
  std::streambuf& source_;
  std::vector<char> buffer_;
  Sha256 hash_;
};

std::string sha256Hex(const std::string& bytes);

/// Throws std::runtime_error naming the path when the file cannot be read.
std::string sha256HexOfFile(const std::string& path);

}  // namespace haptictwin
