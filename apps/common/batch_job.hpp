// Batch offline trajectory generation (haptictwin-batch): one job = a robot, an input (a recorded
// wrench log, or a Cartesian target path that the simulated operator follows) and an output
// trajectory with its JSON sidecar. Jobs come from flags or from a manifest (docs/batch.md).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "haptictwin/io/wrench_log_replay.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/twin_parameters.hpp"
#include "waypoints.hpp"

namespace haptictwin::app {

enum class InputKind { kWrenchLog, kTargetPath };
/// The manifest key `interpolation`: how a wrench log's samples are held (hold, linear).
using Interpolation = WrenchLogInterpolation;

struct BatchJob {
  std::string name;             ///< for reports (default: the output file name)
  std::string where;            ///< "manifest.ini:12 [job name]" or "command line"
  std::string model = "panda";  ///< built-in model (when no urdf is given)
  std::string urdf, base, tip;  ///< URDF file and chain (empty: the URDF defaults)
  double scale = 0.0;           ///< 0: the built-in recommendation, or 1 for a URDF
  std::string q0;               ///< initial q, comma separated (rad or m); empty: home
  bool clamp_initial = false;
  std::string input;  ///< the input file
  InputKind kind = InputKind::kWrenchLog;
  Interpolation interpolation = Interpolation::kHold;  ///< wrench logs: how samples are held
  std::string output;  ///< trajectory CSV; the sidecar is <stem>.json
  std::string engine = "simbody";
  double dt_s = 1e-3;               ///< control period (s)
  double settle_s = 10.0;           ///< target paths: run on after the last target (s)
  double waypoint_tolerance = 0.0;  ///< > 0: also write <stem>.waypoints.csv (rad or m)
  std::string X_HR = "0,0,0,0,0,0", X_EF = "0,0,0,0,0,0";
  TwinParameters params;
  OperatorParameters hand;
  HapticRobotParameters robot;
  std::map<std::string, std::string> settings;  ///< every key = value given, for the sidecar
};

/// Sets one job option by its manifest/flag name (docs/batch.md lists them). Throws
/// std::invalid_argument "<where>: <key>: ..." for unknown keys or bad values.
void setJobOption(BatchJob& job, const std::string& key, const std::string& value,
                  const std::string& where);

/// Every key setJobOption() knows, sorted (the batch tool's flags are exactly these).
std::vector<std::string> jobOptionKeys();

/// Checks that a job has what it needs (input, output, positive dt); throws naming the job.
void checkJob(const BatchJob& job);

struct JobResult {
  bool ok = false;
  std::string error;  ///< the failure, naming file:line where it applies
  std::uint64_t steps = 0;
  double simulated_s = 0.0, wall_s = 0.0, max_speed = 0.0;
  std::string limits_hit;  ///< "boom lower, stick upper" or "-"
  std::vector<std::string> outputs;
  std::uint64_t refused_steps = 0;  ///< steps whose input the twin refused (zero wrench applied)
  std::vector<std::string> notes;   ///< e.g. leftovers of dead processes removed
};

/// Runs one job and publishes its outputs (docs/batch.md, "Outputs"): every output is staged
/// before the run (a bad path fails at once), the trajectory is streamed to its staging file, and
/// all are published when all are complete, the sidecar last. A failed job leaves no output
/// behind and an existing result untouched. A job whose engine failed steps fails.
/// `steps_done` (optional) is advanced as the job runs, for progress reports. Never throws.
JobResult runBatchJob(const BatchJob& job, std::atomic<std::uint64_t>* steps_done) noexcept;

/// The jobs of shard i of n (0 <= i < n): indices i, i+n, i+2n, ... of `count` jobs.
std::vector<std::size_t> selectShard(std::size_t count, unsigned i, unsigned n);

/// Runs the jobs `which` on `threads` workers, after checking every job's outputs against every
/// other job's (checkJobOutputs in batch_outputs.hpp; throws std::runtime_error before any job
/// runs); results[j] for every j in `which` (others stay
/// default). Each job is independent and deterministic, so results do not depend on `threads`.
/// `on_done(j, result)` is called (serialised) when job j finishes; `steps_done` counts steps.
std::vector<JobResult> runBatchJobs(
    const std::vector<BatchJob>& jobs, const std::vector<std::size_t>& which, unsigned threads,
    std::atomic<std::uint64_t>* steps_done,
    const std::function<void(std::size_t, const JobResult&)>& on_done);

/// runBatchJob() with `after_publish` called with "" once the outputs are staged and finished,
/// then with each output path just published (tests: a target changed before the publication,
/// what a reader sees between the renames, or a process killed there).
JobResult runBatchJob(const BatchJob& job, std::atomic<std::uint64_t>* steps_done,
                      const std::function<void(const std::string&)>& after_publish) noexcept;

}  // namespace haptictwin::app
