// The pre-shared key and the HMAC-SHA256 tags (node/packet_auth.hpp): key files and their
// permission checks, tags against RFC 4231 and against libcrypto's own EVP_MAC, sealing and
// constant-time verification, and no allocation (not even inside libcrypto) per tag.
#include <gtest/gtest.h>
#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "crypto_allocations.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

std::vector<std::uint8_t> fromHex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

std::string toHex(const std::uint8_t* p, std::size_t n) {
  static const char kHex[] = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += kHex[p[i] >> 4];
    s += kHex[p[i] & 15];
  }
  return s;
}

std::string fromHexError(const std::string& text) {
  try {
    PresharedKey::fromHex(text, "--key-file k");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PacketAuth, HexKeysParseAndBadOnesAreRefusedNamingWhy) {
  const PresharedKey key = PresharedKey::fromHex("  00112233445566778899AaBbCcDdEeFf\n", "x");
  ASSERT_EQ(key.size(), 16u);
  EXPECT_EQ(toHex(key.data(), key.size()), "00112233445566778899aabbccddeeff");
  EXPECT_EQ(PresharedKey::fromHex(std::string(128, 'f'), "x").size(), 64u);

  const std::string short_key = fromHexError(std::string(30, 'a'));
  EXPECT_NE(short_key.find("--key-file k: a key of 15 bytes: it must have 16 to 64 bytes"),
            std::string::npos)
      << short_key;
  EXPECT_NE(short_key.find(kMakeKeyCommand), std::string::npos);
  const std::string long_key = fromHexError(std::string(130, 'a'));
  EXPECT_NE(long_key.find("a key of 65 bytes"), std::string::npos) << long_key;
  const std::string odd = fromHexError(std::string(33, 'a'));
  EXPECT_NE(odd.find("33 hex digits"), std::string::npos) << odd;
  // A bad byte is shown escaped with its position; the key's other digits are never echoed.
  const std::string bad = fromHexError(
      "0011223344556677\x01"
      "8899aabbccddeeff");
  EXPECT_NE(bad.find("byte 17 is '\\x01'"), std::string::npos) << bad;
  EXPECT_EQ(bad.find("0011223344556677"), std::string::npos) << bad;
  const std::string inner_space = fromHexError("00112233445566778899aabb ccddeeff");
  EXPECT_NE(inner_space.find("byte 25"), std::string::npos) << inner_space;
  EXPECT_NE(fromHexError("").find("a key of 0 bytes"), std::string::npos);
}

class KeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = (std::filesystem::temp_directory_path() /
            ("haptictwin-key-" + std::to_string(::getpid()) + "-" + name))
               .string();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = dir_ + "/key";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void write(const std::string& text, mode_t mode) {
    std::filesystem::remove(path_);  // a read-only one could not be rewritten (without root)
    std::ofstream(path_) << text;
    ASSERT_EQ(::chmod(path_.c_str(), mode), 0);
  }
  std::string loadError(const std::string& path) {
    try {
      loadKeyFile("--key-file", path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }

  std::string dir_, path_;
};

TEST_F(KeyFile, APrivateFileIsLoaded) {
  write(std::string(64, 'c') + "\n", 0600);
  const PresharedKey key = loadKeyFile("--key-file", path_);
  EXPECT_EQ(key.size(), 32u);
  EXPECT_EQ(key.data()[0], 0xCC);
  write(std::string(64, 'c'), 0400);  // read-only for the owner is private too
  EXPECT_EQ(loadKeyFile("--key-file", path_).size(), 32u);
}

TEST_F(KeyFile, GroupOrOtherPermissionsAreRefusedWithTheChmodToRun) {
  for (mode_t mode : {0640, 0604, 0660, 0644, 0610, 0601, 0700 | 0002}) {
    write(std::string(64, 'c'), mode);
    const std::string e = loadError(path_);
    EXPECT_NE(e.find("--key-file " + path_ + ": permissions "), std::string::npos) << e;
    EXPECT_NE(e.find("run: chmod 600 " + path_), std::string::npos) << e;
  }
}

TEST_F(KeyFile, ALinkADirectoryAMissingFileAndAHugeFileAreRefused) {
  write(std::string(64, 'c'), 0600);
  const std::string link = dir_ + "/link";
  ASSERT_EQ(::symlink(path_.c_str(), link.c_str()), 0);
  EXPECT_NE(loadError(link).find("is a symbolic link"), std::string::npos) << loadError(link);
  EXPECT_NE(loadError(dir_).find("not a regular file"), std::string::npos) << loadError(dir_);
  const std::string missing = loadError(dir_ + "/none");
  EXPECT_NE(missing.find("cannot open the key file: No such file or directory"), std::string::npos)
      << missing;
  write(std::string(kMaxKeyFileBytes + 1, ' '), 0600);
  EXPECT_NE(loadError(path_).find("more than a key file's 4096"), std::string::npos)
      << loadError(path_);
  write("not a key", 0600);
  EXPECT_NE(loadError(path_).find("--key-file " + path_ + ": not a hex key: byte 1"),
            std::string::npos)
      << loadError(path_);
  // A binary path is shown escaped.
  EXPECT_NE(loadError(dir_ + "/\x01").find("\\x01"), std::string::npos);
}

TEST_F(KeyFile, AFileOfAnotherOwnerIsRefused) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give the file to another user";
  write(std::string(64, 'c'), 0600);
  ASSERT_EQ(::chown(path_.c_str(), 65534, 65534), 0);
  EXPECT_NE(loadError(path_).find("owned by uid 65534, not by this user"), std::string::npos)
      << loadError(path_);
}

// RFC 4231 test cases 1, 3 and 4 (keys of 20 to 25 bytes; the others are outside 16..64).
TEST(PacketAuth, TagsMatchRfc4231) {
  const std::vector<std::pair<std::string, std::vector<std::uint8_t>>> inputs = {
      {"0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b0b", fromHex("4869205468657265")},
      {"aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa", std::vector<std::uint8_t>(50, 0xdd)},
      {"0102030405060708090a0b0c0d0e0f10111213141516171819", std::vector<std::uint8_t>(50, 0xcd)}};
  const std::string expected[] = {
      "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7",
      "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe",
      "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b"};
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    PacketAuthenticator auth(PresharedKey::fromHex(inputs[k].first, "rfc4231"));
    std::array<std::uint8_t, kTagSize> tag{};
    ASSERT_TRUE(auth.computeTag(inputs[k].second.data(), inputs[k].second.size(), tag.data()));
    EXPECT_EQ(toHex(tag.data(), tag.size()), expected[k]) << "case " << k;
  }
}

// libcrypto's HMAC through EVP_MAC (the allocating high-level API) as the reference.
std::array<std::uint8_t, kTagSize> evpHmac(const std::vector<std::uint8_t>& key,
                                           const std::uint8_t* data, std::size_t len) {
  EVP_MAC* mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  EVP_MAC_CTX* ctx = EVP_MAC_CTX_new(mac);
  char digest[] = "SHA256";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0),
                               OSSL_PARAM_construct_end()};
  std::array<std::uint8_t, kTagSize> tag{};
  std::size_t tag_len = 0;
  const bool ok = EVP_MAC_init(ctx, key.data(), key.size(), params) == 1 &&
                  EVP_MAC_update(ctx, data, len) == 1 &&
                  EVP_MAC_final(ctx, tag.data(), &tag_len, tag.size()) == 1;
  EVP_MAC_CTX_free(ctx);
  EVP_MAC_free(mac);
  EXPECT_TRUE(ok && tag_len == kTagSize);
  return tag;
}

TEST(PacketAuth, TagsMatchLibcryptoEvpMacForEveryKeyAndPacketSize) {
  std::mt19937 rng(14);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t key_bytes : {kMinKeyBytes, std::size_t{32}, std::size_t{63}, kMaxKeyBytes}) {
    std::vector<std::uint8_t> key(key_bytes);
    for (auto& b : key) b = static_cast<std::uint8_t>(byte(rng));
    PacketAuthenticator auth(PresharedKey::fromHex(toHex(key.data(), key.size()), "test"));
    for (std::size_t len : {std::size_t{0}, kHeaderSize, std::size_t{55}, std::size_t{56},
                            std::size_t{64}, kSensorPacketSize, kSetpointPacketSize}) {
      std::vector<std::uint8_t> data(len);
      for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
      std::array<std::uint8_t, kTagSize> tag{};
      ASSERT_TRUE(auth.computeTag(data.data(), len, tag.data()));
      EXPECT_EQ(tag, evpHmac(key, data.data(), len)) << key_bytes << " byte key, " << len;
    }
  }
}

SensorPacket aSensorPacket() {
  SensorPacket p;
  p.session = 0x0123456789ABCDEFULL;
  p.sequence = 258;
  p.wrench_F_H << 1.5, 0, -9.81, 0, 0, 0;
  return p;
}

TEST(PacketAuth, SealSetsTheFlagAndVerifyRejectsEveryTamperedByte) {
  PacketAuthenticator auth(PresharedKey::fromHex(std::string(64, '7'), "test"));
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t len = encode(aSensorPacket(), buf.data(), buf.size());
  ASSERT_EQ(len, kSensorPacketSize);
  EXPECT_FALSE(isTagged(buf.data(), len));
  EXPECT_FALSE(auth.verify(buf.data(), len));                     // untagged
  ASSERT_EQ(auth.seal(buf.data(), len, len + kTagSize - 1), 0u);  // no room for the tag
  const std::size_t sealed = auth.seal(buf.data(), len, buf.size());
  ASSERT_EQ(sealed, kSensorPacketSize + kTagSize);
  EXPECT_TRUE(isTagged(buf.data(), sealed));
  EXPECT_EQ(buf[kHeaderFlagsOffset], kFlagTagged);
  ASSERT_TRUE(auth.verify(buf.data(), sealed));
  SensorPacket decoded;
  EXPECT_EQ(decode(buf.data(), sealed, decoded), DecodeStatus::kOk);

  // Every byte, the tag's included, flipped in one bit: rejected (the flag bit itself too).
  for (std::size_t i = 0; i < sealed; ++i) {
    auto bad = buf;
    bad[i] ^= 0x10;
    EXPECT_FALSE(auth.verify(bad.data(), sealed)) << "byte " << i;
  }
  EXPECT_FALSE(auth.verify(buf.data(), sealed - 1));  // cut short
  EXPECT_FALSE(auth.verify(nullptr, sealed));
  // Another key.
  PacketAuthenticator other(PresharedKey::fromHex(std::string(63, '7') + "6", "test"));
  EXPECT_FALSE(other.verify(buf.data(), sealed));
}

TEST(PacketAuth, NoAllocationPerTagNotEvenInsideLibcrypto) {
  ASSERT_TRUE(g_crypto_counting) << "CRYPTO_set_mem_functions came too late";
  PacketAuthenticator auth(PresharedKey::fromHex(std::string(64, 'a'), "test"));
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  SetpointPacket setpoint;
  setpoint.session = 5;
  const std::uint64_t before = getAllocationCount();
  const std::uint64_t crypto_before = getCryptoAllocationCount();
  int verified = 0;
  for (std::uint64_t k = 1; k <= 2000; ++k) {
    setpoint.sequence = k;
    const std::size_t len = encode(setpoint, buf.data(), buf.size());
    const std::size_t sealed = auth.seal(buf.data(), len, buf.size());
    verified += auth.verify(buf.data(), sealed) ? 1 : 0;
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_EQ(getCryptoAllocationCount() - crypto_before, 0u);
  EXPECT_EQ(verified, 2000);
}

TEST(PacketAuth, TheCountingOfLibcryptoAllocationsWorks) {
  // The check above would pass vacuously if libcrypto's allocations were not seen: EVP_MAC
  // allocates on every use (why the authenticator does not use it per datagram).
  ASSERT_TRUE(g_crypto_counting);
  const std::vector<std::uint8_t> key(32, 1), data(100, 2);
  const std::uint64_t before = getCryptoAllocationCount();
  evpHmac(key, data.data(), data.size());
  EXPECT_GT(getCryptoAllocationCount() - before, 0u);
}

TEST(PacketAuth, FillRandomGivesDifferentBytes) {
  std::array<std::uint8_t, 16> a{}, b{};
  ASSERT_TRUE(fillRandom(a.data(), a.size()));
  ASSERT_TRUE(fillRandom(b.data(), b.size()));
  EXPECT_NE(a, b);  // equal with probability 2^-128
}

// libcrypto's RAND_bytes allocated on a thread's first draw (its generator created) and again
// whenever that generator reseeded: by count, every 2^16 draws, and by time (every 7 min, which
// a test cannot wait for). fillRandom draws from the kernel: a fresh thread's first draw and
// twice the count interval after it allocate nothing, in operator new or inside libcrypto.
TEST(PacketAuth, FillRandomAllocatesNothingOnAFreshThreadNorAfterManyDraws) {
  ASSERT_TRUE(g_crypto_counting);
  constexpr int kOpenSslReseedInterval = 1 << 16;  // OpenSSL 3's secondary reseed_interval
  constexpr int kDraws = 2 * kOpenSslReseedInterval;
  std::uint64_t allocations = 0, crypto_allocations = 0;
  int failures = 0;
  std::thread fresh([&] {
    const std::uint64_t before = getAllocationCount();
    const std::uint64_t crypto_before = getCryptoAllocationCount();
    std::uint8_t nonce[kNonceSize];
    for (int k = 0; k < kDraws; ++k) failures += fillRandom(nonce, sizeof nonce) ? 0 : 1;
    allocations = getAllocationCount() - before;
    crypto_allocations = getCryptoAllocationCount() - crypto_before;
  });
  fresh.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(crypto_allocations, 0u);
}

}  // namespace
}  // namespace haptictwin
