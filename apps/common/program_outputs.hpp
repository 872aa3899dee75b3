// The files haptictwin-program writes from one stem (docs/program.md, "Outputs"): the program CSV,
// the JointTrajectory YAML, the FollowJointTrajectory goal YAML, the velocity plot (PNG, its
// gnuplot script and data) and the JSON sidecar, published last as the completion marker. All
// are checked before any work and staged; nothing is published unless every one is complete.
#pragma once

#include <string>
#include <vector>

#include "stem_outputs.hpp"

namespace haptictwin::app {

using ProgramFile = OutputFile;

/// The outputs of `stem` in publication order, without their bytes; the plot's three only with
/// `plot`. The sidecar is <stem>.json (programSidecarPath).
std::vector<ProgramFile> programOutputFiles(const std::string& stem, bool plot);
std::string programSidecarPath(const std::string& stem);

}  // namespace haptictwin::app
