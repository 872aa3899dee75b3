// The sidecar of a batch job (docs/batch.md, "The sidecar"): what was run, on which model and
// input, with which settings.
#pragma once

#include <string>

#include "batch_job.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {

/// Where a job's model and input came from: the files and the sha256 of the bytes parsed.
struct JobSources {
  std::string model_file;  ///< the URDF path, or "builtin:<name>"
  std::string model_sha256, input_sha256;
};

/// The sidecar of `job` run from q0 (rad or m); its outputs and output_sha256 are left to the
/// publication (runBatchJob), which knows them last.
Sidecar makeJobSidecar(const BatchJob& job, const Eigen::VectorXd& q0, const JobSources& sources);

}  // namespace haptictwin::app
