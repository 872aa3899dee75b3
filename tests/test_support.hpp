// Shared helpers for the tests: where the models and the shared corpus are, random states, and an
// FK reference composed straight from the URDF text (independent of urdfdom and our loader).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin::test {

/// argv of a program called "test" with `args` (which must outlive it).
inline std::vector<const char*> argvOf(const std::vector<std::string>& args) {
  std::vector<const char*> argv = {"test"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  return argv;
}

/// An empty directory of its own under the temporary directory, per process and name (removed
/// first if it exists).
inline std::string tempDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("haptictwin-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

/// models/ in the source tree.
std::string modelsDir();
/// ../shared next to the project root, or "" when it is not there.
std::string sharedDir();

/// tests/data/<name> in the source tree: recorded inputs the tests replay.
std::string testDataPath(const std::string& name);
/// models/<name>.urdf
std::string modelPath(const std::string& name);
/// Names of the models in models/ (file names without .urdf).
std::vector<std::string> modelNames();

/// A chain to test on: a URDF file with base, tip and scale, and a short label for test names.
struct ChainCase {
  std::string label, path, base, tip;
  double scale = 1.0;
};
/// Every model in models/ (at scale 1) and, when ../shared is there, every `ok` chain of the
/// corpus manifest.
std::vector<ChainCase> allChains();
/// Loads a chain case.
RobotModel loadChain(const ChainCase& c);

/// A uniformly random configuration inside the limits (continuous joints in [-pi, pi]).
Eigen::VectorXd randomConfiguration(const RobotModel& model, std::mt19937& rng);

/// Uniform in [-1, 1]^n from `rng` (Eigen's Random() shares rand()'s global state, so results
/// would depend on which tests ran before).
Eigen::VectorXd randomUnitBox(Eigen::Index n, std::mt19937& rng);

/// X_base,tip(q) composed directly from the <joint> origin/axis text of a URDF file with
/// tinyxml (roll-pitch-yaw as URDF defines it), scaling translations and prismatic q by `scale`.
/// `q_by_joint` gives q for each movable joint by name, in model units (rad, or m after scaling).
Eigen::Isometry3d referenceFk(const std::string& urdf_path, const std::string& base,
                              const std::string& tip, double scale,
                              const std::vector<std::pair<std::string, double>>& q_by_joint);

/// Reads a whole file.
std::string readFile(const std::string& path);
/// Writes `text` to a new file under the test temp dir and returns its path.
std::string writeTempFile(const std::string& name, const std::string& text);

}  // namespace haptictwin::test
