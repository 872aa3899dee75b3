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
#include "option_tables.hpp"
#include "option_tables_session.hpp"
#include "session_loop.hpp"

namespace haptictwin::app {
namespace {

// How a new user gets the wrench log that the README's batch example replays.
const char* const kHowToRecordAWrenchLog =
    "record one with haptictwin-run --wrench-log FILE (or use the node's <stem>.wrench.csv)";

// An enum-valued key of the job: the text names, the values they stand for.
template <class E>
OptionEntry<BatchJob> choiceEntry(const char* key, E BatchJob::*m, const char* member,
                                  const char* help,
                                  std::vector<std::pair<std::string, E>> choices) {
  OptionEntry<BatchJob> e = makeEntry<BatchJob>(key, member, kTextValue, help, OptionKind::kEnum);
  for (const auto& c : choices) e.known.push_back(c.first);
  e.set = [m, choices, known = e.known](BatchJob& j, const std::string& t) {
    checkEnumOption(t, known);
    for (const auto& c : choices) {
      if (c.first == t) j.*m = c.second;
    }
  };
  e.get = [m, choices](const BatchJob& j) {
    for (const auto& c : choices) {
      if (c.second == j.*m) return c.first;
    }
    return std::string();
  };
  e.shown = e.get;
  return e;
}

// What to type for an input of the other kind: "add --kind target-path (manifest: kind =
// target-path)" or "use --kind wrench-log, the default (...)", the key and its values from
// batchJobTable().
std::string inputKindFix(const std::vector<std::string>& found_columns) {
  const OptionEntry<BatchJob>& kind = *findEntry(batchJobTable(), "kind");
  BatchJob j;
  j.kind = found_columns == posePathColumns() ? InputKind::kTargetPath : InputKind::kWrenchLog;
  const std::string value = kind.get(j);
  const bool is_default = j.kind == BatchJob{}.kind;  // then the user gave the other one
  return (is_default ? "use --" : "add --") + kind.key + " " + value +
         (is_default ? ", the default" : "") + " (manifest: " + kind.key + " = " + value + ")";
}

}  // namespace

const OptionTable<BatchJob>& batchJobTable() {
  using J = BatchJob;
  static const OptionTable<J> table = [] {
    OptionTable<J> own = {
        pathOrNameEntry<J>("name", HT_MEMBER(J, name),
                           "name of the job in reports (default: the output)"),
        pathOrNameEntry<J>("input", HT_MEMBER(J, input),
                           "the input file: a wrench log or a target path"),
        choiceEntry<InputKind>(
            "kind", HT_MEMBER(J, kind), "what the input is",
            {{"wrench-log", InputKind::kWrenchLog}, {"target-path", InputKind::kTargetPath}}),
        choiceEntry<Interpolation>(
            "interpolation", HT_MEMBER(J, interpolation),
            "wrench logs: how samples are held between rows",
            {{"hold", Interpolation::kHold}, {"linear", Interpolation::kLinear}}),
        pathOrNameEntry<J>("output", HT_MEMBER(J, output),
                           "trajectory CSV; the sidecar is <stem>.json"),
        dtEntry<J>(HT_MEMBER(J, dt_s)),
        numberEntry<J>("settle", HT_MEMBER(J, settle_s), "s",
                       "target paths: run on after the last target"),
        numberEntry<J>("waypoint-tolerance", HT_MEMBER(J, waypoint_tolerance), "rad or m",
                       "> 0: also write <stem>.waypoints.csv"),
        countEntry<J, std::size_t>("output-every", HT_MEMBER(J, output_every), "steps",
                                   "trajectory CSV: every N-th step and the last (the twin "
                                   "still steps every dt)",
                                   1, kMaxOutputEvery),
    };
    return concat(concat(concat(own, project(twinOptionTable(), &J::twin)),
                         project(operatorTable(), &J::hand)),
                  project(hapticRobotTable(), &J::robot));
  }();
  return table;
}

std::vector<std::string> jobOptionKeys() {
  return tableKeys(batchJobTable());
}

boost::program_options::options_description describeBatchJobFlags() {
  namespace po = boost::program_options;
  po::options_description flags(
      "One job from flags, or the keys of a manifest section (docs/batch.md); default in []");
  static const BatchJob defaults;
  for (const OptionEntry<BatchJob>& e : batchJobTable()) {
    const std::string shown = e.shown(defaults);
    flags.add(boost::make_shared<po::option_description>(
        e.key.c_str(), textSemantic(e),
        (describeHelp(e.help, e.unit, e.kind, e.known) + (shown.empty() ? "" : " [" + shown + "]"))
            .c_str()));
  }
  return flags;
}

void setJobOption(BatchJob& job, const std::string& key, const std::string& value,
                  const std::string& where) {
  setOption(batchJobTable(), job, key, value, where);
  job.settings[key] = value;
}

void checkJob(const BatchJob& job) {
  if (job.input.empty()) throw std::runtime_error(job.where + ": the job has no input");
  if (job.output.empty()) throw std::runtime_error(job.where + ": the job has no output");
  try {  // dt bounded below too (kMinControlPeriod_s), settle as a duration
    checkControlPeriod(job.dt_s, job.twin.params.max_dt_s, job.where);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  if (!std::isfinite(job.settle_s) || job.settle_s < 0.0) {
    throw std::runtime_error(job.where + ": settle = " + shortestText(job.settle_s) +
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
// the sidecar `info` (completed with the outputs it vouches for and the CSV's and waypoints'
// sha256), then publishes them, the sidecar last; `published` gets every output path.
void publishJob(JobOutputs& out, JobRecording& recording, double waypoint_tolerance, Sidecar info,
                const SessionSummary& summary,
                const std::function<void(const std::string&)>& after_publish,
                std::vector<std::string>& published, std::string& output_sha256) {
  recording.finish();
  if (out.waypoints) recording.writeWaypoints(out.waypoints->stream(), waypoint_tolerance);
  out.csv().finish();
  for (const auto& f : out.files) published.push_back(f->getPath());
  info.outputs.assign(published.begin(), published.end() - 1);  // those the sidecar vouches for
  info.output_sha256 = output_sha256 = sha256HexOfFile(out.csv().getStagingPath());
  if (out.waypoints) {
    out.waypoints->finish();
    info.waypoints_sha256 = sha256HexOfFile(out.waypoints->getStagingPath());
  }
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
    // Named as the manifest's keys; the job's where is the report's prefix (main).
    BuiltTwin built = makeTwin(job.twin, job.dt_s, "dt", "");
    const LoadedModel& loaded = built.loaded;
    Twin& twin = built.twin;
    Sidecar info = makeJobSidecar(job, loaded.q0);                // the model named and hashed
    setSceneSource(info, job.twin.contact, built.contact.get());  // the scene as loaded
    const bool path_job = job.kind == InputKind::kTargetPath;
    // One open, one read: the sha256 recorded is of the bytes parsed.
    std::ifstream input_file =
        path_job ? openTextInput(job.input, "a target path CSV")
                 : openTextInput(job.input, "a wrench log CSV", kHowToRecordAWrenchLog);
    HashingInput hashed(*input_file.rdbuf());
    std::istream input(&hashed);
    const std::vector<TimedRow> rows = [&] {
      try {
        return readTimedCsv(input, job.input, path_job ? posePathColumns() : wrenchLogColumns());
      } catch (const TimedCsvKindError& e) {
        throw std::runtime_error(e.problem() + ": " + inputKindFix(e.found()));
      }
    }();
    info.input_sha256 = hashed.finishHex();

    // A wrench log's sample at t is applied in the step starting at t: the last one included.
    const std::size_t steps =
        countSteps(rows.back().time_s + (path_job ? job.settle_s : 0.0), job.dt_s,
                   shownPath(job.input) + (path_job ? ": the last target's time plus settle"
                                                    : ": the last sample's time"),
                   StepRounding::kThroughEnd);

    // Every output is staged now, so that a bad path fails before the run.
    JobOutputs out = stageJobOutputs(job, r.notes);
    JobRecording recording(twin, steps + 1, path_job, out.csv().stream(), out.waypoints != nullptr,
                           job.output_every, built.contact != nullptr);
    SessionSummary summary(twin);
    if (built.contact) summary.setContact(*built.contact);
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

    publishJob(out, recording, job.waypoint_tolerance, info, summary, after_publish, r.outputs,
               r.output_sha256);
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = e.what();  // the staged files remove themselves; published ones stay complete
    r.outputs.clear();
    r.output_sha256.clear();
  } catch (...) {
    r.error = "unknown error";
    r.outputs.clear();
    r.output_sha256.clear();
  }
  return r;
}

}  // namespace haptictwin::app
