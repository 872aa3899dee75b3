#include "job_sidecar.hpp"

#include "option_table.hpp"

namespace haptictwin::app {

Sidecar makeJobSidecar(const BatchJob& job, const Eigen::VectorXd& q0) {
  Sidecar info = describeJob(job, q0);
  setModelSource(info, job.twin.model);
  return info;
}

Sidecar describeJob(const BatchJob& job, const Eigen::VectorXd& q0) {
  Sidecar info;
  info.job = job.name;
  info.defined_at = job.where;
  info.model_file = modelFileOf(job.twin.model);
  info.input = job.input;
  // The names as the manifest spells them, from the one table that reads them.
  info.input_kind = findEntry(batchJobTable(), "kind")->get(job);
  info.interpolation = findEntry(batchJobTable(), "interpolation")->get(job);
  info.dt_s = job.dt_s;
  info.q0 = q0;
  info.params = job.twin.params;
  info.X_HR = job.twin.X_HR;
  info.X_EF = job.twin.X_EF;
  info.contact = job.twin.contact;  // its scene_sha256 is the file's (makeJobSidecar's caller)
  info.settings = job.settings;
  return info;
}

}  // namespace haptictwin::app
