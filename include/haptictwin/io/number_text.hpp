// The one way a number is written for people and for text that is read back (messages, --help
// defaults, option values that round-trip): the fewest significant digits that read back to the
// same double, so 1000.0001 is not shown as 1000 and 0.03 not as 0.029999999999999999.
#pragma once

#include <algorithm>
#include <charconv>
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

/// Longest text csvNumber() writes: std::to_chars' shortest form of a double is at most 24
/// characters ("-2.2250738585072014e-308").
inline constexpr std::size_t kMaxCsvNumberChars = 24;

/// Writes exactly what std::to_chars(first, last, v) writes (shortest round trip: replays are
/// bit-exact) and returns the end; [first, last) must hold kMaxCsvNumberChars. Whole numbers
/// below 10000 in magnitude (limit states, step statuses, zeros: a fifth of a trajectory's cells)
/// skip the general algorithm: their fixed form is their shortest, as to_chars would choose.
inline char* csvNumber(char* first, char* last, double v) noexcept {
  if (v > -1e4 && v < 1e4) {  // false for NaN
    const int whole = static_cast<int>(v);
    // -0.0 equals 0 but is written "-0": the general path keeps it.
    if (static_cast<double>(whole) == v && (whole != 0 || !std::signbit(v))) {
      return std::to_chars(first, last, whole).ptr;
    }
  }
  return std::to_chars(first, last, v).ptr;
}

}  // namespace haptictwin
