#include "job_sidecar.hpp"

namespace haptictwin::app {

Sidecar makeJobSidecar(const BatchJob& job, const Eigen::VectorXd& q0, const JobSources& sources) {
  Sidecar info;
  info.job = job.name;
  info.defined_at = job.where;
  info.model_file = sources.model_file;
  info.model_sha256 = sources.model_sha256;
  info.input = job.input;
  info.input_sha256 = sources.input_sha256;
  info.input_kind = job.kind == InputKind::kTargetPath ? "target-path" : "wrench-log";
  info.interpolation = job.interpolation == Interpolation::kHold ? "hold" : "linear";
  info.dt_s = job.dt_s;
  info.q0 = q0;
  info.params = job.twin.params;
  info.X_HR = job.twin.X_HR;
  info.X_EF = job.twin.X_EF;
  info.settings = job.settings;
  return info;
}

}  // namespace haptictwin::app
