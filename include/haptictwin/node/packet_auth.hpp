// Authentication of protocol datagrams with a pre-shared key (docs/protocol.md, "Key"):
// HMAC-SHA256 over every byte of a packet, computed and verified with OpenSSL's libcrypto.
//
// The key comes from a file (`--key-file PATH`, never the command line): hex text, whitespace
// trimmed, kMinKeyBytes to kMaxKeyBytes bytes, in a regular file owned by the user with no group
// or other permission bits. Make one with kMakeKeyCommand (created 0600, never readable by
// others, not even between its creation and a chmod).
//
// loadKeyFile() and the PacketAuthenticator constructor may allocate and throw; seal(), verify()
// and computeTag() never allocate, block or throw (called once per datagram), nor does
// fillRandom() (the handshake's nonces and session ids).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "haptictwin/node/protocol.hpp"

namespace haptictwin {

inline constexpr std::size_t kMinKeyBytes = 16;  ///< 32 hex digits
/// The shell command that makes a key file "key" (32 bytes), quoted by every hint and help text.
inline constexpr const char* kMakeKeyCommand = "(umask 077 && openssl rand -hex 32 > key)";
inline constexpr std::size_t kMaxKeyBytes = 64;  ///< 128 hex digits
/// The largest key file read (bytes): the longest key with generous whitespace around it.
inline constexpr std::size_t kMaxKeyFileBytes = 4096;

/// A pre-shared key of kMinKeyBytes..kMaxKeyBytes bytes. The destructor wipes it.
class PresharedKey {
 public:
  PresharedKey() noexcept = default;
  ~PresharedKey();
  PresharedKey(const PresharedKey& other) noexcept = default;
  PresharedKey& operator=(const PresharedKey& other) noexcept = default;

  /// Parses hex text (upper or lower case; leading and trailing whitespace ignored). where names
  /// the source in errors (e.g. "--key-file /path"). Throws std::runtime_error naming where and
  /// what is wrong (a non-hex character and its position, an odd digit count, too short or too
  /// long) with how to make a valid key.
  static PresharedKey fromHex(std::string_view text, const std::string& where);

  const std::uint8_t* data() const noexcept { return bytes_.data(); }
  std::size_t size() const noexcept { return size_; }

 private:
  std::array<std::uint8_t, kMaxKeyBytes> bytes_{};
  std::size_t size_ = 0;
};

/// Reads the key of option (e.g. "--key-file") from path. Refused (std::runtime_error naming the
/// option and the path, shown escaped) unless path is a regular file (symbolic links are not
/// followed), owned by the effective user, with no group or other permission bits (the message
/// says "chmod 600 PATH"), at most kMaxKeyFileBytes long and a valid hex key (fromHex).
PresharedKey loadKeyFile(const std::string& option, const std::string& path);

/// HMAC-SHA256 with one key, prepared once. Not thread-safe: one per thread (the node's cycle
/// and the device's loop each own theirs).
class PacketAuthenticator {
 public:
  /// Prepares libcrypto's HMAC for key. Throws std::runtime_error if libcrypto fails.
  explicit PacketAuthenticator(const PresharedKey& key);
  ~PacketAuthenticator();
  PacketAuthenticator(const PacketAuthenticator&) = delete;
  PacketAuthenticator& operator=(const PacketAuthenticator&) = delete;

  /// Writes the kTagSize-byte HMAC-SHA256 of data[0, len) into tag. False if libcrypto failed
  /// (tag then zeroed).
  bool computeTag(const std::uint8_t* data, std::size_t len, std::uint8_t* tag) noexcept;

  /// Seals the encoded packet buf[0, len): sets kFlagTagged in its header and appends the tag
  /// over buf[0, len) (flag included). Returns len + kTagSize, or 0 if len < kHeaderSize,
  /// capacity < len + kTagSize or libcrypto failed.
  std::size_t seal(std::uint8_t* buf, std::size_t len, std::size_t capacity) noexcept;

  /// True if buf[0, len) has kFlagTagged set and ends with the tag of the bytes before it,
  /// compared in constant time (CRYPTO_memcmp). False for an untagged or too short datagram.
  bool verify(const std::uint8_t* buf, std::size_t len) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// True if the header flags of buf[0, len) announce a tag (len >= kHeaderSize and kFlagTagged).
bool isTagged(const std::uint8_t* buf, std::size_t len) noexcept;

/// Fills out[0, len) with cryptographically strong random bytes from the kernel's CSPRNG
/// (getrandom, GRND_NONBLOCK; EINTR retried). False if it failed, would block (its pool not yet
/// initialised, early boot) or returned fewer bytes (out then unspecified). Never allocates,
/// blocks or throws, on any thread, first call or later: unlike libcrypto's RAND_bytes, which
/// allocates and locks whenever its per-thread generator reseeds (by count and every 7 min).
bool fillRandom(std::uint8_t* out, std::size_t len) noexcept;

}  // namespace haptictwin
