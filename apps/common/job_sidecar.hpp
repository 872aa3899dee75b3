// The sidecar of a batch job (docs/batch.md, "The sidecar"): what was run, on which model and
// input, with which settings.
#pragma once

#include <string>

#include "batch_job.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {

/// The sidecar of `job` run from q0 (rad or m), its model named and hashed (setModelSource); the
/// input's sha256 is left to the reader of the input (the bytes parsed), its outputs and
/// output_sha256 to the publication (runBatchJob), which knows them last.
Sidecar makeJobSidecar(const BatchJob& job, const Eigen::VectorXd& q0);

/// makeJobSidecar() without model_sha256 (left empty): what `job` would record, its model named
/// but not read (--skip-done hashes each file once, FileHashes).
Sidecar describeJob(const BatchJob& job, const Eigen::VectorXd& q0);

}  // namespace haptictwin::app
