#include "haptictwin/util/sha256.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <stdexcept>
#include <vector>

namespace haptictwin {

struct Sha256::Context {
  struct Free {
    void operator()(EVP_MD_CTX* ctx) const noexcept { EVP_MD_CTX_free(ctx); }
  };
  std::unique_ptr<EVP_MD_CTX, Free> md{EVP_MD_CTX_new()};
};

namespace {

[[noreturn]] void failCrypto(const char* what) {
  throw std::runtime_error(std::string("sha256: libcrypto ") + what + " failed");
}

}  // namespace

Sha256::Sha256() : context_(std::make_unique<Context>()) {
  if (!context_->md || EVP_DigestInit_ex(context_->md.get(), EVP_sha256(), nullptr) != 1) {
    failCrypto("EVP_DigestInit_ex");
  }
}

Sha256::~Sha256() = default;
Sha256::Sha256(Sha256&&) noexcept = default;
Sha256& Sha256::operator=(Sha256&&) noexcept = default;

void Sha256::update(const char* data, std::size_t size) {
  if (size > 0 && EVP_DigestUpdate(context_->md.get(), data, size) != 1) {
    failCrypto("EVP_DigestUpdate");
  }
}

std::string Sha256::finishHex() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(context_->md.get(), digest, &length) != 1)
    failCrypto("EVP_DigestFinal_ex");
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 0xFu];
  }
  return out;
}

HashingInput::HashingInput(std::streambuf& source)
    : source_(source), buffer_(std::size_t{1} << 16) {}

HashingInput::int_type HashingInput::underflow() {
  const std::streamsize n =
      source_.sgetn(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  if (n <= 0) return traits_type::eof();
  hash_.update(buffer_.data(), static_cast<std::size_t>(n));
  setg(buffer_.data(), buffer_.data(), buffer_.data() + n);
  return traits_type::to_int_type(buffer_[0]);
}

std::string HashingInput::finishHex() {
  setg(nullptr, nullptr, nullptr);  // what the reader left unread is hashed too
  while (underflow() != traits_type::eof()) {
  }
  return hash_.finishHex();
}

std::string sha256Hex(const std::string& bytes) {
  Sha256 hash;
  hash.update(bytes.data(), bytes.size());
  return hash.finishHex();
}

std::string sha256HexOfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open to compute its sha256");
  Sha256 hash;
  std::vector<char> chunk(1 << 16);
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    hash.update(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(path + ": read error while computing its sha256");
  return hash.finishHex();
}

}  // namespace haptictwin
