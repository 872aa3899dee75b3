// Batch offline trajectory generation (haptictwin-batch): one job = a robot, an input (a recorded
// wrench log, or a Cartesian target path that the simulated operator follows) and an output
// trajectory with its JSON sidecar. Jobs come from flags or from a manifest (docs/batch.md).
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "app_options.hpp"
#include "haptictwin/io/wrench_log_replay.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/twin_parameters.hpp"
#include "option_table.hpp"
#include "waypoints.hpp"

namespace haptictwin::app {

enum class InputKind { kWrenchLog, kTargetPath };

/// Largest output-every (steps): 1e6 steps is 17 min at 1 kHz, longer than a CSV whose rows are
/// that far apart is useful for; a larger value is far more likely a slip of the keyboard. Any N
/// at or above a job's steps already keeps only its first and last rows.
inline constexpr std::size_t kMaxOutputEvery = 1000000;
/// The manifest key `interpolation`: how a wrench log's samples are held (hold, linear).
using Interpolation = WrenchLogInterpolation;

struct BatchJob {
  std::string name;   ///< for reports (default: the output file name)
  std::string where;  ///< "manifest.ini:12 [job name]" or "command line"
  /// The model (twin.model.builtin, .urdf, ...), twin.params, twin.X_HR, twin.X_EF, twin.engine.
  TwinOptions twin;
  std::string input;  ///< the input file
  InputKind kind = InputKind::kWrenchLog;
  Interpolation interpolation = Interpolation::kHold;  ///< wrench logs: how samples are held
  std::string output;               ///< trajectory CSV; the sidecar is <stem>.json
  double dt_s = 1e-3;               ///< control period (s)
  double settle_s = 10.0;           ///< target paths: run on after the last target (s)
  double waypoint_tolerance = 0.0;  ///< > 0: also write <stem>.waypoints.csv (rad or m)
  /// The trajectory CSV keeps every N-th step and the last (docs/batch.md, "--output-every"); the
  /// twin still steps every dt, and the summary and the waypoints still see every step.
  std::size_t output_every = 1;
  OperatorParameters hand;
  HapticRobotParameters robot;
  std::map<std::string, std::string> settings;  ///< every key = value given, for the sidecar
};

/// Every key of a job: its own (name, input, kind, interpolation, output, dt, settle,
/// waypoint-tolerance), the twin's (twinOptionTable), the hand's (operatorTable) and the
/// simulated robot's (hapticRobotTable): the manifest keys and the batch tool's flags.
const OptionTable<BatchJob>& batchJobTable();

/// The batch tool's job flags: one --key per batchJobTable() entry, each a text that
/// setJobOption() reads (so a flag and a manifest line are parsed alike), with its unit in --help.
boost::program_options::options_description describeBatchJobFlags();

/// Sets one job option by its manifest/flag name (docs/batch.md lists them). Throws
/// std::invalid_argument "<where>: <key> = <value>: ..." for unknown keys or bad values.
void setJobOption(BatchJob& job, const std::string& key, const std::string& value,
                  const std::string& where);

/// Every key setJobOption() knows, sorted (the batch tool's flags are exactly these).
std::vector<std::string> jobOptionKeys();

/// Checks that a job has what it needs (input, output, positive dt); throws naming the job.
void checkJob(const BatchJob& job);

struct JobResult {
  bool ok = false;
  /// The failure, naming file:line where it applies; the report prefixes the job's where.
  std::string error;
  std::uint64_t steps = 0;
  double simulated_s = 0.0, wall_s = 0.0, max_speed = 0.0;
  std::string limits_hit;            ///< "boom lower, stick upper" or "-"
  std::vector<std::string> outputs;  ///< every output published, the sidecar last
  std::string output_sha256;         ///< the trajectory CSV's sha256, as its sidecar records it
  /// Not run: --skip-done found it complete (job_done.hpp); the figures are its sidecar's.
  bool done = false;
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
