// The files a batch job writes, and the checks made on them before any job runs: no output may
// be another job's output or any job's input, nor something other than a regular file.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "batch_job.hpp"

namespace haptictwin::app {

struct JobOutputFile {
  std::string path;
  std::string role;  ///< "trajectory", "waypoints" or "sidecar"
};

/// `path` with its directory made real (absolute, symbolic links and ".." resolved as far as it
/// exists) and its name kept: two outputs are the same file when these are equal.
std::string normalisedOutputPath(const std::string& path);

/// `path` made real (absolute, every symbolic link and ".." resolved as far as it exists).
std::string normalisedInput(const std::string& path);

/// The files a run reads (inputs, URDFs, a config), keyed by normalised path and by (device,
/// inode), so that checking an output against all of them is a look-up (log n), not a scan.
/// The one input-vs-output check of haptictwin-batch and haptictwin-run.
class InputIndex {
 public:
  struct Input {
    std::string path;   ///< as given
    std::string role;   ///< "input", "URDF", "scene", "config"
    std::string where;  ///< who reads it: "jobs.ini:3 [a]", "--urdf"
  };
  void add(const std::string& path, std::string role, std::string where);
  /// The input that writing `output` would destroy: the same normalised path or the same file
  /// (device and inode, a hard link or a symbolic link to it); nullptr when none.
  const Input* find(const std::string& output) const;

 private:
  std::vector<Input> inputs_;
  std::map<std::string, std::size_t> by_path_;
  std::map<std::pair<dev_t, ino_t>, std::size_t> by_id_;
};

/// The outputs of `job` in publication order: the trajectory CSV, the waypoints (with
/// waypoint-tolerance > 0), and the sidecar <stem>.json, which is published last.
std::vector<JobOutputFile> jobOutputFiles(const BatchJob& job);

/// Creates the missing directories above `output` (as the closed-loop apps' --output-dir does), so
/// that a run never fails after its simulation for want of a directory. Throws std::runtime_error
/// naming the output, the directory and the reason (a parent that is a file, a loop of symbolic
/// links, no permission) when they cannot be created. The one rule of batch, run and the node.
void createOutputDirectory(const std::string& output);

/// Throws std::runtime_error naming both jobs (where they are defined) and both paths when two
/// outputs of `jobs` are the same file (same real directory, same name), when an output is a
/// job's input or URDF (also under another name: same device and inode), or when an output
/// exists and is not a regular file. When all pass, creates the outputs' missing directories
/// (createOutputDirectory; its error names the job), so that nothing is created for a refused
/// manifest and no job simulates towards a directory that cannot exist. kLeave (--list) checks
/// alike and creates nothing.
enum class OutputDirectories { kCreate, kLeave };
void checkJobOutputs(const std::vector<BatchJob>& jobs,
                     OutputDirectories directories = OutputDirectories::kCreate);

/// Checks a file the run writes besides the jobs' outputs (`flag`, "--report") as checkJobOutputs
/// checks an output: throws std::runtime_error "<flag> <path>: ..." when it exists and is not a
/// regular file, is any job's input, URDF or output, or is one of `inputs` (path and role: the
/// manifest, a report merged); then creates its missing directories.
void checkRunOutput(const std::string& flag, const std::string& path,
                    const std::vector<BatchJob>& jobs,
                    const std::vector<std::pair<std::string, std::string>>& inputs);

}  // namespace haptictwin::app
