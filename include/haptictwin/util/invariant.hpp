// Checks of internal invariants: conditions that hold unless our own code (or a caller breaking
// a documented "caller guarantees" contract) is wrong, like Simbody's SimTK_ASSERT and Drake's
// DRAKE_DEMAND. Not for user input: bad input gets a ParameterError, ConfigurationError or
// ModelError naming what and where (errors.hpp); a failed invariant is a bug, so the program
// prints file:line, the condition and a message to stderr and aborts.
//
// Compiled in when NDEBUG is not defined or when HAPTICTWIN_CHECK_INVARIANTS is defined (the
// CMake option of that name; tools/sanitize-and-fuzz.sh turns it on); compiled out otherwise, so
// the Release build pays nothing. A failing check allocates nothing (write(2) only), so checks
// may sit on the real-time path.
#pragma once

#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <cstring>

#if !defined(NDEBUG) || defined(HAPTICTWIN_CHECK_INVARIANTS)
#define HAPTICTWIN_INVARIANTS_ENABLED 1
#else
#define HAPTICTWIN_INVARIANTS_ENABLED 0
#endif

namespace haptictwin {

/// Whether HAPTICTWIN_INVARIANT checks are compiled into this translation unit.
inline constexpr bool kInvariantChecksEnabled = HAPTICTWIN_INVARIANTS_ENABLED != 0;

namespace detail {

inline void writeToStderr(const char* text) noexcept {
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  static_cast<void>(ignored);  // nothing better to do while aborting
}

/// Prints "file:line: invariant failed: condition: message" and aborts. Never allocates.
[[noreturn]] inline void failInvariant(const char* file, int line, const char* condition,
                                       const char* message) noexcept {
  char line_text[16] = {};
  std::to_chars(line_text, line_text + sizeof(line_text) - 1, line);
  const char* const parts[] = {
      file, ":", line_text, ": invariant failed: ", condition, ": ", message, "\n"};
  for (const char* part : parts) writeToStderr(part);
  std::abort();
}

}  // namespace detail
}  // namespace haptictwin

/// HAPTICTWIN_INVARIANT(condition, "message"): aborts with file:line, the condition and the
/// message when `condition` is false and checks are enabled. Disabled, `condition` is not
/// evaluated (only type-checked). `message` is a string literal.
#if HAPTICTWIN_INVARIANTS_ENABLED
#define HAPTICTWIN_INVARIANT(condition, message) \
  ((condition) ? static_cast<void>(0)            \
               : ::haptictwin::detail::failInvariant(__FILE__, __LINE__, #condition, message))
#else
#define HAPTICTWIN_INVARIANT(condition, message) static_cast<void>(sizeof((condition) ? 1 : 0))
#endif
