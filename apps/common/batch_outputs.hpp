// The files a batch job writes, and the checks made on them before any job runs: no output may
// be another job's output or any job's input, nor something other than a regular file.
#pragma once

#include <string>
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

/// The outputs of `job` in publication order: the trajectory CSV, the waypoints (with
/// waypoint-tolerance > 0), and the sidecar <stem>.json, which is published last.
std::vector<JobOutputFile> jobOutputFiles(const BatchJob& job);

/// Throws std::runtime_error naming both jobs (where they are defined) and both paths when two
/// outputs of `jobs` are the same file (same real directory, same name), when an output is a
/// job's input or URDF (also under another name: same device and inode), or when an output
/// exists and is not a regular file.
void checkJobOutputs(const std::vector<BatchJob>& jobs);

}  // namespace haptictwin::app
