// HMAC-SHA256 (RFC 2104) on libcrypto's SHA-256. The key's inner and outer padded blocks are
// hashed once, at construction, into two SHA256_CTX states; each tag copies them (plain
// structs) and hashes the datagram. OpenSSL 3's EVP_MAC, HMAC_CTX and EVP_MD_CTX all allocate
// on every re-initialisation (measured: 2, 2 and 1 allocations per tag, docs/protocol.md), so
// the per-datagram path uses the SHA256_* functions, deprecated in 3.0 but shipped, which never
// allocate. tests/test_packet_auth.cpp checks the tags against RFC 4231 and EVP_MAC.
#define OPENSSL_SUPPRESS_DEPRECATED
#include "haptictwin/node/packet_auth.hpp"

#include <fcntl.h>
#include <openssl/crypto.h>
#include <openssl/sha.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {

namespace {

constexpr std::size_t kShaBlockBytes = 64;  // SHA-256's block: a key up to this is zero-padded
static_assert(kMaxKeyBytes <= kShaBlockBytes, "longer keys would first be hashed (RFC 2104)");
static_assert(SHA256_DIGEST_LENGTH == kTagSize);

const std::string kMakeKeyHint =
    std::string("make one with: ") + kMakeKeyCommand + " (docs/protocol.md#key)";

int hexValue(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool isSpace(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

}  // namespace

PresharedKey::~PresharedKey() {
  OPENSSL_cleanse(bytes_.data(), bytes_.size());
}

PresharedKey PresharedKey::fromHex(std::string_view text, const std::string& where) {
  std::size_t begin = 0, end = text.size();
  while (begin < end && isSpace(text[begin])) ++begin;
  while (end > begin && isSpace(text[end - 1])) --end;
  const std::size_t digits = end - begin;
  for (std::size_t i = begin; i < end; ++i) {
    if (hexValue(text[i]) < 0) {
      // Never echo the key itself: only the offending byte and where it is.
      throw std::runtime_error(where + ": not a hex key: byte " + std::to_string(i + 1) + " is " +
                               quoteInput(text.substr(i, 1)) +
                               " (only 0-9, a-f, A-F, with whitespace around); " + kMakeKeyHint);
    }
  }
  if (digits % 2 != 0) {
    throw std::runtime_error(where + ": " + std::to_string(digits) +
                             " hex digits: a key is whole bytes, an even number of digits; " +
                             kMakeKeyHint);
  }
  if (digits < 2 * kMinKeyBytes || digits > 2 * kMaxKeyBytes) {
    throw std::runtime_error(where + ": a key of " + std::to_string(digits / 2) +
                             " bytes: it must have " + std::to_string(kMinKeyBytes) + " to " +
                             std::to_string(kMaxKeyBytes) + " bytes (" +
                             std::to_string(2 * kMinKeyBytes) + " to " +
                             std::to_string(2 * kMaxKeyBytes) + " hex digits); " + kMakeKeyHint);
  }
  PresharedKey key;
  key.size_ = digits / 2;
  for (std::size_t k = 0; k < key.size_; ++k) {
    key.bytes_[k] = static_cast<std::uint8_t>(16 * hexValue(text[begin + 2 * k]) +
                                              hexValue(text[begin + 2 * k + 1]));
  }
  return key;
}

PresharedKey loadKeyFile(const std::string& option, const std::string& path) {
  const std::string where = option + " " + shownPath(path);
  // O_NOFOLLOW: the checks below are of the file itself, never of a link's target.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    if (err == ELOOP) {
      throw std::runtime_error(where + ": is a symbolic link; give the key file itself");
    }
    throw std::runtime_error(where + ": cannot open the key file: " + std::strerror(err));
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw std::runtime_error(where + ": cannot stat the key file: " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    throw std::runtime_error(where + ": not a regular file; give a file holding the hex key");
  }
  if (st.st_uid != ::geteuid()) {
    throw std::runtime_error(where + ": owned by uid " + std::to_string(st.st_uid) +
                             ", not by this user (uid " + std::to_string(::geteuid()) +
                             "): a key must be private to the user who runs this program");
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%03o", static_cast<unsigned>(st.st_mode & 0777));
    throw std::runtime_error(where + ": permissions " + mode +
                             " let the group or others access the key; run: chmod 600 " +
                             shownPath(path));
  }
  if (st.st_size > static_cast<off_t>(kMaxKeyFileBytes)) {
    throw std::runtime_error(where + ": " + std::to_string(st.st_size) +
                             " bytes, more than a key file's " + std::to_string(kMaxKeyFileBytes) +
                             "; " + kMakeKeyHint);
  }
  // Read one byte more than the bound: a file that grew since fstat is still refused.
  char text[kMaxKeyFileBytes + 1];
  std::size_t size = 0;
  while (size < sizeof text) {
    const ssize_t n = ::read(fd, text + size, sizeof text - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(where + ": cannot read the key file: " + std::strerror(errno));
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  if (size > kMaxKeyFileBytes) {
    OPENSSL_cleanse(text, sizeof text);
    throw std::runtime_error(where + ": more than a key file's " +
                             std::to_string(kMaxKeyFileBytes) + " bytes; " + kMakeKeyHint);
  }
  try {
    PresharedKey key = PresharedKey::fromHex(std::string_view(text, size), where);
    OPENSSL_cleanse(text, sizeof text);
    return key;
  } catch (...) {
    OPENSSL_cleanse(text, sizeof text);
    throw;
  }
}

struct PacketAuthenticator::Impl {
  SHA256_CTX inner{};  // after hashing key XOR ipad
  SHA256_CTX outer{};  // after hashing key XOR opad
  SHA256_CTX work{};
  unsigned char inner_digest[SHA256_DIGEST_LENGTH] = {};
  ~Impl() {
    OPENSSL_cleanse(&inner, sizeof inner);
    OPENSSL_cleanse(&outer, sizeof outer);
    OPENSSL_cleanse(&work, sizeof work);
  }
};

PacketAuthenticator::PacketAuthenticator(const PresharedKey& key)
    : impl_(std::make_unique<Impl>()) {
  if (key.size() < kMinKeyBytes || key.size() > kMaxKeyBytes) {
    throw std::runtime_error("PacketAuthenticator: a key of " + std::to_string(key.size()) +
                             " bytes; it must have " + std::to_string(kMinKeyBytes) + " to " +
                             std::to_string(kMaxKeyBytes));
  }
  unsigned char ipad[kShaBlockBytes], opad[kShaBlockBytes];
  for (std::size_t i = 0; i < kShaBlockBytes; ++i) {
    const unsigned char k = i < key.size() ? key.data()[i] : 0;
    ipad[i] = static_cast<unsigned char>(k ^ 0x36u);
    opad[i] = static_cast<unsigned char>(k ^ 0x5cu);
  }
  const bool ok =
      SHA256_Init(&impl_->inner) == 1 && SHA256_Update(&impl_->inner, ipad, sizeof ipad) == 1 &&
      SHA256_Init(&impl_->outer) == 1 && SHA256_Update(&impl_->outer, opad, sizeof opad) == 1;
  OPENSSL_cleanse(ipad, sizeof ipad);
  OPENSSL_cleanse(opad, sizeof opad);
  if (!ok) throw std::runtime_error("PacketAuthenticator: libcrypto's SHA-256 failed");
}

PacketAuthenticator::~PacketAuthenticator() = default;

bool PacketAuthenticator::computeTag(const std::uint8_t* data, std::size_t len,
                                     std::uint8_t* tag) noexcept {
  Impl& s = *impl_;
  s.work = s.inner;
  bool ok = SHA256_Update(&s.work, data, len) == 1 && SHA256_Final(s.inner_digest, &s.work) == 1;
  s.work = s.outer;
  ok = ok && SHA256_Update(&s.work, s.inner_digest, sizeof s.inner_digest) == 1 &&
       SHA256_Final(tag, &s.work) == 1;
  if (!ok) std::memset(tag, 0, kTagSize);
  return ok;
}

std::size_t PacketAuthenticator::seal(std::uint8_t* buf, std::size_t len,
                                      std::size_t capacity) noexcept {
  if (buf == nullptr || len < kHeaderSize || capacity < len || capacity - len < kTagSize) return 0;
  buf[kHeaderFlagsOffset] = static_cast<std::uint8_t>(buf[kHeaderFlagsOffset] | kFlagTagged);
  if (!computeTag(buf, len, buf + len)) return 0;
  return len + kTagSize;
}

bool PacketAuthenticator::verify(const std::uint8_t* buf, std::size_t len) noexcept {
  if (!isTagged(buf, len) || len < kHeaderSize + kTagSize) return false;
  std::uint8_t tag[kTagSize];
  if (!computeTag(buf, len - kTagSize, tag)) return false;
  return CRYPTO_memcmp(tag, buf + len - kTagSize, kTagSize) == 0;
}

bool isTagged(const std::uint8_t* buf, std::size_t len) noexcept {
  return buf != nullptr && len >= kHeaderSize && (buf[kHeaderFlagsOffset] & kFlagTagged) != 0;
}

bool fillRandom(std::uint8_t* out, std::size_t len) noexcept {
  // The kernel's CSPRNG, not libcrypto's RAND_bytes: OpenSSL 3's per-thread generator reseeds
  // by count and by time (every 7 min, its primary every hour) and allocates and locks when it
  // does, which a real-time loop must not. getrandom allocates nothing and takes no user-space
  // lock; GRND_NONBLOCK: never block in a cycle (EAGAIN before the pool is initialised: false).
  // A short read (not expected for a nonce's few bytes) is a failure too, as is EAGAIN.
  ssize_t n;
  do {
    n = ::getrandom(out, len, GRND_NONBLOCK);
  } while (n < 0 && errno == EINTR);
  return n >= 0 && static_cast<std::size_t>(n) == len;
}

}  // namespace haptictwin
