#include "batch_job.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include "app_options.hpp"
#include "batch_inputs.hpp"
#include "batch_outputs.hpp"
#include "failed_steps.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/util/sha256.hpp"
#include "haptictwin/util/step_count.hpp"
#include "job_recording.hpp"
#include "job_sidecar.hpp"
#include "job_statistics.hpp"
#include "session_loop.hpp"

namespace haptictwin::app {
namespace {

// `key` "" for a setter: setJobOption names the manifest key itself ("dt = fast: ...").
double toNumber(const std::string& key, const std::string& value) {
  return parseNumbers(key, value, 1)[0];
}

using Setter = std::function<void(BatchJob&, const std::string&)>;

// A numeric field of a part of the job (job.params.d_joint, job.hand.max_force_N, ...).
template <class Part>
Setter numberIn(Part BatchJob::*part, double Part::*field) {
  return [part, field](BatchJob& j, const std::string& v) { (j.*part).*field = toNumber("", v); };
}

const std::map<std::string, Setter>& jobSetters() {
  auto number = [](double BatchJob::*field) -> Setter {
    return [field](BatchJob& j, const std::string& v) { j.*field = toNumber("", v); };
  };
  static const std::map<std::string, Setter> setters = {
      {"name", [](BatchJob& j, const std::string& v) { j.name = v; }},
      {"model", [](BatchJob& j, const std::string& v) { j.model = v; }},
      {"urdf", [](BatchJob& j, const std::string& v) { j.urdf = v; }},
      {"base", [](BatchJob& j, const std::string& v) { j.base = v; }},
      {"tip", [](BatchJob& j, const std::string& v) { j.tip = v; }},
      {"scale", number(&BatchJob::scale)},
      {"q0", [](BatchJob& j, const std::string& v) { j.q0 = v; }},
      {"clamp-initial",
       [](BatchJob& j, const std::string& v) {
         if (v != "true" && v != "false") throw std::invalid_argument("expected true or false");
         j.clamp_initial = v == "true";
       }},
      {"input", [](BatchJob& j, const std::string& v) { j.input = v; }},
      {"kind",
       [](BatchJob& j, const std::string& v) {
         if (v == "wrench-log") {
           j.kind = InputKind::kWrenchLog;
         } else if (v == "target-path") {
           j.kind = InputKind::kTargetPath;
         } else {
           throw std::invalid_argument(quoteInput(v) + " (known: wrench-log, target-path)");
         }
       }},
      {"interpolation",
       [](BatchJob& j, const std::string& v) {
         if (v == "hold") {
           j.interpolation = Interpolation::kHold;
         } else if (v == "linear") {
           j.interpolation = Interpolation::kLinear;
         } else {
           throw std::invalid_argument(quoteInput(v) + " (known: hold, linear)");
         }
       }},
      {"output", [](BatchJob& j, const std::string& v) { j.output = v; }},
      {"engine",
       [](BatchJob& j, const std::string& v) {
         parseEngineKind(v);
         j.engine = v;
       }},
      {"dt", number(&BatchJob::dt_s)},
      {"settle", number(&BatchJob::settle_s)},
      {"waypoint-tolerance", number(&BatchJob::waypoint_tolerance)},
      {"X_HR",
       [](BatchJob& j, const std::string& v) {
         parsePose("X_HR", v);
         j.X_HR = v;
       }},
      {"X_EF",
       [](BatchJob& j, const std::string& v) {
         parsePose("X_EF", v);
         j.X_EF = v;
       }},
      {"m-main", numberIn(&BatchJob::params, &TwinParameters::m_main_kg)},
      {"I-main", numberIn(&BatchJob::params, &TwinParameters::I_main_kgm2)},
      {"m-other", numberIn(&BatchJob::params, &TwinParameters::m_other_kg)},
      {"I-other", numberIn(&BatchJob::params, &TwinParameters::I_other_kgm2)},
      {"d-joint", numberIn(&BatchJob::params, &TwinParameters::d_joint)},
      {"d-cart-p", numberIn(&BatchJob::params, &TwinParameters::d_cart_p_Nspm)},
      {"d-cart-theta", numberIn(&BatchJob::params, &TwinParameters::d_cart_theta_Nmsprad)},
      {"hand-stiffness", numberIn(&BatchJob::hand, &OperatorParameters::stiffness_Npm)},
      {"hand-rot-stiffness", numberIn(&BatchJob::hand, &OperatorParameters::stiffness_Nmprad)},
      {"hand-damping", numberIn(&BatchJob::hand, &OperatorParameters::damping_Nspm)},
      {"hand-rot-damping", numberIn(&BatchJob::hand, &OperatorParameters::damping_Nmsprad)},
      {"max-hand-force", numberIn(&BatchJob::hand, &OperatorParameters::max_force_N)},
      {"max-hand-moment", numberIn(&BatchJob::hand, &OperatorParameters::max_moment_Nm)},
      {"robot-frequency", numberIn(&BatchJob::robot, &HapticRobotParameters::natural_frequency_hz)},
      {"robot-damping-ratio", numberIn(&BatchJob::robot, &HapticRobotParameters::damping_ratio)},
      {"robot-delay", numberIn(&BatchJob::robot, &HapticRobotParameters::transport_delay_ms)},
  };
  return setters;
}

}  // namespace

std::vector<std::string> jobOptionKeys() {
  std::vector<std::string> keys;
  for (const auto& [key, setter] : jobSetters()) keys.push_back(key);
  return keys;
}

void setJobOption(BatchJob& job, const std::string& key, const std::string& value,
                  const std::string& where) {
  const std::map<std::string, Setter>& setters = jobSetters();
  auto it = setters.find(key);
  if (it == setters.end()) {
    std::string known;
    for (const auto& [k, s] : setters) known += (known.empty() ? "" : ", ") + k;
    throw std::invalid_argument(where + ": unknown key " + quoteInput(key) + " (known: " + known +
                                ")");
  }
  try {
    it->second(job, value);
    if (const OptionRange* range = findOptionRange(key)) checkInRange(*range, toNumber(key, value));
  } catch (const std::exception& e) {
    throw std::invalid_argument(where + ": " + key + " = " + shownInput(value) + ": " + e.what());
  }
  job.settings[key] = value;
}

void checkJob(const BatchJob& job) {
  if (job.input.empty()) throw std::runtime_error(job.where + ": the job has no input");
  if (job.output.empty()) throw std::runtime_error(job.where + ": the job has no output");
  try {  // dt bounded below too (kMinControlPeriod_s), settle as a duration
    checkControlPeriod(job.dt_s, job.params.max_dt_s, job.where);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (!std::isfinite(job.settle_s) || job.settle_s < 0.0) {
    throw std::runtime_error(job.where + ": settle = " + formatDefault(job.settle_s) +
                             " s: expected a finite duration >= 0 s");
  }
}

std::vector<std::size_t> selectShard(std::size_t count, unsigned i, unsigned n) {
  if (n == 0 || i >= n) {
    throw std::invalid_argument("shard " + std::to_string(i) + "/" + std::to_string(n) +
                                ": expected 0 <= i < N");
  }
  std::vector<std::size_t> out;
  for (std::size_t j = i; j < count; j += n) out.push_back(j);
  return out;
}

std::vector<JobResult> runBatchJobs(
    const std::vector<BatchJob>& jobs, const std::vector<std::size_t>& which, unsigned threads,
    std::atomic<std::uint64_t>* steps_done,
    const std::function<void(std::size_t, const JobResult&)>& on_done) {
  checkJobOutputs(jobs);  // all of them, not only `which`: shards must not collide either
  std::vector<JobResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < which.size();) {
      const std::size_t j = which[k];
      results[j] = runBatchJob(jobs[j], steps_done);
      if (on_done) {
        std::lock_guard<std::mutex> lock(done_mutex);
        on_done(j, results[j]);
      }
    }
  };
  std::vector<std::thread> pool;
  const std::size_t n =
      std::min<std::size_t>(std::max(1u, threads), std::max<std::size_t>(1, which.size()));
  for (std::size_t t = 0; t < n; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  return results;
}

namespace {

// A job's outputs, staged before its run (docs/batch.md, "Outputs"): the trajectory CSV, the
// waypoints (with waypoint-tolerance > 0) and the sidecar, in publication order.
struct JobOutputs {
  std::vector<std::unique_ptr<StagedFile>> files;
  StagedFile* waypoints = nullptr;
  StagedFile& csv() { return *files.front(); }
  StagedFile& sidecar() { return *files.back(); }
};

// Leftovers of dead processes at the outputs are removed and noted in `notes`.
JobOutputs stageJobOutputs(const BatchJob& job, std::vector<std::string>& notes) {
  JobOutputs out;
  for (const JobOutputFile& f : jobOutputFiles(job)) {
    for (const std::string& gone : removeDeadPartials(f.path)) {
      notes.push_back("removed " + gone + ", left by a process that is no longer running");
    }
    out.files.push_back(std::make_unique<StagedFile>(f.path));
  }
  if (job.waypoint_tolerance > 0.0) out.waypoints = out.files[1].get();
  return out;
}

// Writes the rest of the trajectory, the waypoints within `waypoint_tolerance` (rad or m) and
// the sidecar `info` (completed with the outputs it vouches for and the CSV's sha256), then
// publishes them, the sidecar last; `published` gets every output path.
void publishJob(JobOutputs& out, JobRecording& recording, double waypoint_tolerance, Sidecar info,
                const SessionSummary& summary,
                const std::function<void(const std::string&)>& after_publish,
                std::vector<std::string>& published) {
  recording.flush();
  if (out.waypoints) recording.writeWaypoints(out.waypoints->stream(), waypoint_tolerance);
  out.csv().finish();
  for (const auto& f : out.files) published.push_back(f->getPath());
  info.outputs.assign(published.begin(), published.end() - 1);  // those the sidecar vouches for
  info.output_sha256 = sha256HexOfFile(out.csv().getStagingPath());
  writeSidecarJson(out.sidecar().stream(), info, summary);
  std::vector<StagedFile*> data = {&out.csv()};
  if (out.waypoints) data.push_back(out.waypoints);
  publishWithMarkerLast(data, out.sidecar(), after_publish);
}

}  // namespace

JobResult runBatchJob(const BatchJob& job, std::atomic<std::uint64_t>* steps_done) noexcept {
  return runBatchJob(job, steps_done, {});
}

JobResult runBatchJob(const BatchJob& job, std::atomic<std::uint64_t>* steps_done,
                      const std::function<void(const std::string&)>& after_publish) noexcept {
  JobResult r;
  try {
    checkJob(job);
    checkJobOutputs({job});
    const auto wall_start = std::chrono::steady_clock::now();
    ModelOptions mo;
    mo.builtin = job.model;
    mo.urdf = job.urdf;
    mo.base = job.base;
    mo.tip = job.tip;
    mo.scale = job.scale;
    mo.q0 = job.q0;
    mo.clamp_initial = job.clamp_initial;
    const LoadedModel loaded = loadModel(mo);
    const std::string model_file = job.urdf.empty() ? "builtin:" + job.model : job.urdf;
    const std::string model_sha =
        job.urdf.empty() ? sha256Hex(getBuiltinModel(job.model).urdf) : sha256HexOfFile(job.urdf);
    const bool path_job = job.kind == InputKind::kTargetPath;
    // One open, one read: the sha256 recorded is of the bytes parsed.
    std::ifstream input_file =
        openTextInput(job.input, path_job ? "a target path CSV" : "a wrench log CSV");
    HashingInput hashed(*input_file.rdbuf());
    std::istream input(&hashed);
    const std::vector<TimedRow> rows =
        readTimedCsv(input, job.input, path_job ? posePathColumns() : wrenchLogColumns());
    const std::string input_sha = hashed.finishHex();

    Twin twin =
        makeTwin(loaded, job.params, job.X_HR, job.X_EF, job.engine, job.dt_s, job.where + ": dt");
    // A wrench log's sample at t is applied in the step starting at t: the last one included.
    const std::size_t steps =
        countSteps(rows.back().time_s + (path_job ? job.settle_s : 0.0), job.dt_s,
                   shownPath(job.input) + (path_job ? ": the last target's time plus settle"
                                                    : ": the last sample's time"),
                   StepRounding::kThroughEnd);

    // Every output is staged now, so that a bad path fails before the run.
    JobOutputs out = stageJobOutputs(job, r.notes);
    JobRecording recording(twin, steps + 1, path_job, out.csv().stream(), out.waypoints != nullptr);
    SessionSummary summary(twin);
    FailedStepWatch failures(twin);
    SessionLoopOptions loop_options;
    loop_options.steps_done = steps_done;
    SessionLoop loop(twin, summary, failures, loop_options);
    if (path_job) {
      followTargetPath(twin, rows, job.hand, job.robot, job.dt_s, steps, loop, recording);
    } else {
      replayWrenchLog(twin, rows, job.interpolation, job.dt_s, steps, loop, recording);
    }
    failures.check(job.input, steps);

    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    summary.setWallTime(r.wall_s);
    fillJobStatistics(summary, *loaded.model, twin.getNumRefusedSteps(), r);

    publishJob(out, recording, job.waypoint_tolerance,
               makeJobSidecar(job, loaded.q0, {model_file, model_sha, input_sha}), summary,
               after_publish, r.outputs);
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = e.what();  // the staged files remove themselves; published ones stay complete
    r.outputs.clear();
  } catch (...) {
    r.error = "unknown error";
    r.outputs.clear();
  }
  return r;
}

}  // namespace haptictwin::app
