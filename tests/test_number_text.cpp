// shortestText: the one way numbers are written in messages and in option text read back.
#include "haptictwin/io/number_text.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace haptictwin {
namespace {

TEST(ShortestText, FewestDigitsThatReadBackWholeNumbersInFull) {
  EXPECT_EQ(shortestText(0.03), "0.03");
  EXPECT_EQ(shortestText(1e-4), "0.0001");
  EXPECT_EQ(shortestText(1000.0001), "1000.0001");
  EXPECT_EQ(shortestText(3000.0), "3000");
  EXPECT_EQ(shortestText(-50.0), "-50");
  EXPECT_EQ(shortestText(1e300), "1e+300");
  EXPECT_EQ(shortestText(1e6), "1e+06");
  EXPECT_EQ(shortestText(1234567.0), "1234567");
  EXPECT_EQ(shortestText(604800.0), "604800");
  EXPECT_EQ(shortestText(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(shortestText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(shortestText(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(shortestText(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(ShortestText, EveryTextReadsBackToTheSameDouble) {
  for (double v : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 123456789.123456789, 9007199254740993.0,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(), -1e15 - 0.5}) {
    EXPECT_EQ(std::strtod(shortestText(v).c_str(), nullptr), v) << shortestText(v);
  }
}

// csvNumber is std::to_chars' text, byte for byte (the trajectory CSV must not change): on both
// sides of its whole-number path's bounds, at the signed zeros, and on random doubles.
std::string toCharsText(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}

std::string csvNumberText(double v) {
  char buf[kMaxCsvNumberChars];
  return std::string(buf, csvNumber(buf, buf + sizeof(buf), v));
}

TEST(CsvNumber, WritesExactlyWhatToCharsWrites) {
  for (int i = -20000; i <= 20000; ++i) {
    for (double v :
         {static_cast<double>(i), i + 0.5, std::nextafter(static_cast<double>(i), 0.0)}) {
      ASSERT_EQ(csvNumberText(v), toCharsText(v)) << v;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0, -0.0, 1e4, -1e4, 9999.0, -9999.0, 1e5, 1e300, -inf, inf,
                   std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min(), -2.2250738585072014e-308}) {
    EXPECT_EQ(csvNumberText(v), toCharsText(v)) << v;
  }
  std::mt19937_64 bits(18);
  for (int k = 0; k < 1000000; ++k) {
    std::uint64_t b = bits();
    double v;
    std::memcpy(&v, &b, sizeof(v));  // every exponent, sign and mantissa
    ASSERT_EQ(csvNumberText(v), toCharsText(v)) << b;
  }
}

}  // namespace
}  // namespace haptictwin
