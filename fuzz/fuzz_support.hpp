// Shared by the libFuzzer targets: the input as a file (the readers take paths), the oracle for
// error messages, and how a target reports a finding (print, then abort so that libFuzzer saves
// the input). docs/testing.md says how to run the targets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace haptictwin::fuzz {

/// Longest error message accepted (bytes). A message echoes input only shortened (~80 chars per
/// echoed value), so even with a path, a list of the known keys (~500 bytes) and a few echoes it
/// stays far below this; an echo of a whole input line of the targets' -max_len (>= 4096 bytes)
/// exceeds it.
inline constexpr std::size_t kMaxMessageBytes = 2048;

/// Prints "FUZZ FINDING: <what>" to stderr and aborts (libFuzzer then saves the input).
[[noreturn]] void finding(const std::string& what);

/// Checks a refusal's message: at most kMaxMessageBytes, valid UTF-8, and no control bytes other
/// than '\n' and '\t' (input must be echoed escaped). Calls finding() otherwise. Setting the
/// environment variable HAPTICTWIN_FUZZ_MESSAGES=0 skips the check, to look for crashes and hangs
/// behind a known message defect (diagnostics only: CI never sets it).
void checkMessage(const char* message);

/// Writes the input to an anonymous in-memory file (memfd, created once per process) and returns
/// a path that opens it ("/proc/self/fd/N"): nothing is left on disk.
const std::string& writeInputFile(const std::uint8_t* data, std::size_t size);

}  // namespace haptictwin::fuzz
