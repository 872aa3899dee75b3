// shortestText: the one way numbers are written in messages and in option text read back.
#include "haptictwin/io/number_text.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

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

}  // namespace
}  // namespace haptictwin
