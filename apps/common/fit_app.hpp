// haptictwin-fit (docs/fit.md): does the programmed robot fit the haptic robot, and where to put
// it. The tool's whole run, for its main() and the tests.
#pragma once

#include <ostream>

namespace haptictwin::app {

/// Exit codes: 0 it fits (the workspace's coverage at least --target-coverage, every session row
/// reachable), kFitDoesNotFit when it does not (the report and files are written), 2 for an
/// error (nothing is written; main() prints it).
inline constexpr int kFitDoesNotFit = 1;

/// Parses argv, checks, prints the report on `out`, writes the outputs. Throws on an error.
int runFitApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace haptictwin::app
