// The files haptictwin-program writes from one stem (docs/program.md, "Outputs"): the program CSV,
// the JointTrajectory YAML, the FollowJointTrajectory goal YAML, the velocity plot (PNG, its
// gnuplot script and data) and the JSON sidecar, published last as the completion marker. All
// are checked before any work and staged; nothing is published unless every one is complete.
#pragma once

#include <string>
#include <vector>

#include "batch_outputs.hpp"

namespace haptictwin::app {

/// One output: its path, its role in the sidecar ("csv", "yaml", "goal_yaml", "png", "png_gp",
/// "png_dat") and its bytes.
struct ProgramFile {
  std::string role, path, bytes;
};

/// The outputs of `stem` in publication order, without their bytes; the plot's three only with
/// `plot`. The sidecar is <stem>.json (programSidecarPath).
std::vector<ProgramFile> programOutputFiles(const std::string& stem, bool plot);
std::string programSidecarPath(const std::string& stem);

/// Before any work: removes dead staging files of every output, refuses (std::invalid_argument
/// naming both, and the option that gave the input) an output that is an input of `inputs`
/// (also under another name) or another output, and a target that is not a regular file
/// (std::runtime_error), then creates the missing directories.
void checkProgramOutputs(const std::vector<ProgramFile>& files, const std::string& sidecar,
                         const InputIndex& inputs, std::ostream& log);

/// Stages every file of `data` and `sidecar_bytes`, then publishes them with the sidecar last
/// (publishWithMarkerLast). On any failure nothing new is published and no staging file stays.
void publishProgramOutputs(const std::vector<ProgramFile>& data, const std::string& sidecar,
                           const std::string& sidecar_bytes);

}  // namespace haptictwin::app
