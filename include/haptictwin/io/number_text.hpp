// The one way a number is written for people and for text that is read back (messages, --help
// defaults, option values that round-trip): the fewest significant digits that read back to the
// same double, so 1000.0001 is not shown as 1000 and 0.03 not as 0.029999999999999999.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace haptictwin {

/// `v` with the fewest significant digits that read back to it exactly, in %g notation
/// ("0.03", "0.0001", "1000.0001", "1e+06", "1234567"), whole numbers below 1e6 in full ("3000",
/// not "3e+03", as printf's default %g writes them); "inf", "-inf" and "nan" for the non-finite
/// values.
inline std::string shortestText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  int digits = 1;  // 17 significant digits always read back
  char buf[32];
  for (; digits < 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  const double magnitude = std::abs(v);
  if (magnitude >= 1.0 && magnitude < 1e6) {  // every integer digit, no exponent
    digits = std::max(digits, static_cast<int>(std::floor(std::log10(magnitude))) + 1);
  }
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

}  // namespace haptictwin
