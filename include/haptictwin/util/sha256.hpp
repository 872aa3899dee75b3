// SHA-256 (FIPS 180-4) of a file or a string, as lower-case hex: the batch sidecars record which
// exact model file a trajectory came from.
#pragma once

#include <array>
#include <cstdint>
#include <streambuf>
#include <string>
#include <vector>

namespace haptictwin {

/// Incremental SHA-256: a file is hashed in chunks, so its size never has to fit in memory.
class Sha256 {
 public:
  void update(const char* data, std::size_t size);
  /// The digest as 64 lower-case hex digits; the object is spent after it.
  std::string finishHex();

 private:
  std::array<std::uint32_t, 8> h_ = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                     0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::array<unsigned char, 64> block_{};
  std::size_t used_ = 0;
  std::uint64_t length_ = 0;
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
