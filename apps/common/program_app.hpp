// haptictwin-program's run (docs/program.md): read the session, resolve the model and the limits,
// make the program, check it, retime it, check again, write and publish the outputs (sidecar
// last), then with --ros2-publish deliver the retimed program; a report on stdout.
#pragma once

#include <ostream>

namespace haptictwin::app {

/// Exit codes: 0 done, 1 the files are written but the ROS 2 delivery failed, 2 nothing was
/// published (bad options, input, model, limits or outputs: the apps' rule, docs/limits.md).
inline constexpr int kProgramDeliveryFailed = 1;

/// The whole run; throws for every failure before the files are published (exit 2 in main).
int runProgramApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace haptictwin::app
