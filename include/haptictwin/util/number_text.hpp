// The one way a number is written for people and for text that is read back (messages, --help
// defaults, option values that round-trip): the shortest decimal that reads back to the same
// double (std::to_chars), so 1000.0001 is not shown as 1000 and 0.03 not as 0.029999999999999999.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

namespace haptictwin {

/// `v` as the shortest text that reads back to it exactly ("0.03", "1e+300"); "inf", "-inf" and
/// "nan" for the non-finite values.
inline std::string shortestText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];  // the longest shortest form of a double is 24 characters
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace haptictwin
