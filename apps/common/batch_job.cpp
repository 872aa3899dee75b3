#include "batch_job.hpp"
#include "sidecar.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include "app_options.hpp"
#include "batch_outputs.hpp"
#include "failed_steps.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/sim/closed_loop.hpp"
#include "haptictwin/util/sha256.hpp"
#include "haptictwin/util/step_count.hpp"
#include "option_tables.hpp"

namespace haptictwin::app {
namespace {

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

}  // namespace

const OptionTable<BatchJob>& batchJobTable() {
  using J = BatchJob;
  static const OptionTable<J> table = [] {
    OptionTable<J> own = {
        textEntry<J>("name", HT_MEMBER(J, name),
                     "name of the job in reports (default: the output)"),
        textEntry<J>("input", HT_MEMBER(J, input), "the input file: a wrench log or a target path"),
        choiceEntry<InputKind>(
            "kind", HT_MEMBER(J, kind), "what the input is",
            {{"wrench-log", InputKind::kWrenchLog}, {"target-path", InputKind::kTargetPath}}),
        choiceEntry<Interpolation>(
            "interpolation", HT_MEMBER(J, interpolation),
            "wrench logs: how samples are held between rows",
            {{"hold", Interpolation::kHold}, {"linear", Interpolation::kLinear}}),
        textEntry<J>("output", HT_MEMBER(J, output), "trajectory CSV; the sidecar is <stem>.json"),
        numberEntry<J>("dt", HT_MEMBER(J, dt_s), "s", "control period"),
        numberEntry<J>("settle", HT_MEMBER(J, settle_s), "s",
                       "target paths: run on after the last target"),
        numberEntry<J>("waypoint-tolerance", HT_MEMBER(J, waypoint_tolerance), "rad or m",
                       "> 0: also write <stem>.waypoints.csv"),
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
        e.key.c_str(), po::value<std::string>(),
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

std::vector<std::size_t> reduceWaypoints(const std::vector<double>& times,
                                         const std::vector<std::vector<double>>& q,
                                         double tolerance) {
  const std::size_t num_joints = q.empty() ? 0 : q.front().size();
  std::vector<double> flat;
  flat.reserve(q.size() * num_joints);
  for (const std::vector<double>& row : q) flat.insert(flat.end(), row.begin(), row.end());
  return reduceWaypoints(times, flat, num_joints, tolerance);
}

std::vector<std::size_t> reduceWaypoints(const std::vector<double>& times,
                                         const std::vector<double>& q, std::size_t num_joints,
                                         double tolerance) {
  const std::size_t n = times.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  auto at = [&](std::size_t row, std::size_t j) { return q[row * num_joints + j]; };
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack = {{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = 0.0;
    std::size_t worst_i = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double s = (times[i] - times[a]) / (times[b] - times[a]);
      for (std::size_t j = 0; j < num_joints; ++j) {
        const double d = std::abs(at(i, j) - ((1 - s) * at(a, j) + s * at(b, j)));
        if (d > worst) {
          worst = d;
          worst_i = i;
        }
      }
    }
    if (worst > tolerance) {
      keep[worst_i] = true;
      stack.push_back({a, worst_i});
      stack.push_back({worst_i, b});
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(i);
  }
  return out;
}

namespace {

// Rows recorded in memory before they are written to the staged CSV: the memory of a job does
// not grow with its length (about 1.6 MB for a 7-joint arm).
constexpr std::size_t kChunkRows = 4096;

// Streams the recorded trajectory to the staged CSV, and keeps the q history that the waypoint
// reduction needs (bounded by kMaxRecordingBytes), only when waypoints are written.
class JobRecording {
 public:
  JobRecording(const BatchJob& job, const Twin& twin, std::size_t rows, std::ostream& csv,
               bool keep_q)
      : twin_(twin),
        n_(static_cast<std::size_t>(twin.getModel().getNumJoints())),
        recorder_(twin.getModel(), std::min(rows, kChunkRows), job.kind == InputKind::kTargetPath),
        csv_(csv),
        keep_q_(keep_q) {
    writeTrajectoryCsvHeader(csv_, recorder_);
    if (keep_q_) {
      checkRecordingSize(rows, n_ + 1, "waypoint-tolerance (the q of every step)");
      times_.reserve(rows);
      q_.reserve(rows * n_);
    }
  }

  void record(const Vector6d& wrench_F_H, const Eigen::Isometry3d* X_HF_actual = nullptr) {
    recorder_.record(twin_, wrench_F_H, X_HF_actual);
    if (recorder_.isFull()) flush();
    if (keep_q_) {
      times_.push_back(twin_.getTime());
      for (std::size_t i = 0; i < n_; ++i) q_.push_back(twin_.getQ()[static_cast<int>(i)]);
    }
  }

  void flush() {
    writeTrajectoryCsvRows(csv_, recorder_);
    recorder_.clear();
  }

  void writeWaypoints(std::ostream& out, double tolerance) const {
    out << "time_s";
    for (const Joint& j : twin_.getModel().getJoints()) out << ",q_" << j.name;
    out << "\n";
    out.precision(17);
    for (std::size_t row : reduceWaypoints(times_, q_, n_, tolerance)) {
      out << times_[row];
      for (std::size_t j = 0; j < n_; ++j) out << "," << q_[row * n_ + j];
      out << "\n";
    }
  }

 private:
  const Twin& twin_;
  std::size_t n_;
  TrajectoryRecorder recorder_;
  std::ostream& csv_;
  bool keep_q_;
  std::vector<double> times_, q_;
};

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
    BuiltTwin built = makeTwin(job.twin, job.dt_s, job.where + ": dt");
    const LoadedModel& loaded = built.loaded;
    Twin& twin = built.twin;
    const ModelOptions& mo = job.twin.model;
    const std::string model_file = mo.urdf.empty() ? "builtin:" + mo.builtin : mo.urdf;
    const std::string model_sha =
        mo.urdf.empty() ? sha256Hex(getBuiltinModel(mo.builtin).urdf) : sha256HexOfFile(mo.urdf);
    const bool path_job = job.kind == InputKind::kTargetPath;
    // One open, one read: the sha256 recorded is of the bytes parsed.
    std::ifstream input_file =
        openTextInput(job.input, path_job ? "a target path CSV" : "a wrench log CSV");
    HashingInput hashed(*input_file.rdbuf());
    std::istream input(&hashed);
    const std::vector<TimedRow> rows =
        readTimedCsv(input, job.input, path_job ? posePathColumns() : wrenchLogColumns());
    const std::string input_sha = hashed.finishHex();

    const TwinPlacement& placement = twin.getPlacement();
    // A wrench log's sample at t is applied in the step starting at t: the last one included.
    const std::size_t steps =
        countSteps(rows.back().time_s + (path_job ? job.settle_s : 0.0), job.dt_s,
                   shownPath(job.input) + (path_job ? ": the last target's time plus settle"
                                                    : ": the last sample's time"),
                   StepRounding::kThroughEnd);

    // Every output is staged now, so that a bad path fails before the run.
    std::vector<std::unique_ptr<StagedFile>> staged;
    for (const JobOutputFile& f : jobOutputFiles(job)) {
      for (const std::string& gone : removeDeadPartials(f.path)) {
        r.notes.push_back("removed " + gone + ", left by a process that is no longer running");
      }
      staged.push_back(std::make_unique<StagedFile>(f.path));
    }
    StagedFile& csv = *staged.front();
    StagedFile& sidecar = *staged.back();
    StagedFile* waypoints = job.waypoint_tolerance > 0.0 ? staged[1].get() : nullptr;

    JobRecording recording(job, twin, steps + 1, csv.stream(), waypoints != nullptr);
    recording.record(Vector6d::Zero(), path_job ? &twin.getX_HF_setpoint() : nullptr);
    SessionSummary summary(twin);
    FailedStepWatch failures(twin);

    if (!path_job) {
      std::size_t next = 0;  // first sample with time > t
      for (std::size_t k = 0; k < steps; ++k) {
        const double t = static_cast<double>(k) * job.dt_s;
        while (next < rows.size() && rows[next].time_s <= t) ++next;
        Vector6d w = Vector6d::Zero();  // before the first sample: no wrench
        if (next > 0) {
          const TimedRow& a = rows[next - 1];
          for (int i = 0; i < 6; ++i) w[i] = a.values[static_cast<size_t>(i)];
          if (job.interpolation == Interpolation::kLinear && next < rows.size()) {
            const TimedRow& b = rows[next];
            const double s = (t - a.time_s) / (b.time_s - a.time_s);
            for (int i = 0; i < 6; ++i) {
              w[i] =
                  (1 - s) * a.values[static_cast<size_t>(i)] + s * b.values[static_cast<size_t>(i)];
            }
          }
        }
        twin.step(job.dt_s, w);
        failures.afterStep(t);
        summary.add(twin);
        summary.sampleFeltMass(twin);
        recording.record(w);
        if (steps_done && (k % 1024) == 1023) steps_done->fetch_add(1024);
      }
    } else {
      std::vector<TimedPose> poses;
      for (const TimedRow& row : rows) {
        const auto& v = row.values;
        // The target of E in R, as a target of the handle F in H.
        poses.push_back({row.time_s, placement.X_HR * makePose(v[0], v[1], v[2], v[3], v[4], v[5]) *
                                         placement.X_EF});
      }
      SimulatedHapticRobot robot(job.robot, job.dt_s, twin.getX_HF_setpoint());
      const SimulatedOperator hand(job.hand, OperatorTarget::waypoints(std::move(poses)));
      ClosedLoop loop(twin, robot, hand, job.dt_s);
      for (std::size_t k = 0; k < steps; ++k) {
        const double t = twin.getTime();
        loop.step();
        failures.afterStep(t);
        summary.add(twin);
        summary.sampleFeltMass(twin);
        recording.record(loop.getMeasuredWrench(), &robot.getX_HF());
        if (steps_done && (k % 1024) == 1023) steps_done->fetch_add(1024);
      }
    }
    if (steps_done) steps_done->fetch_add(steps % 1024);
    failures.check(job.input, steps);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    summary.setWallTime(r.wall_s);
    r.steps = summary.getNumSteps();
    r.simulated_s = summary.getSimulatedTime();
    r.refused_steps = twin.getNumRefusedSteps();
    const RobotModel& model = *loaded.model;
    std::string hits;
    for (int i = 0; i < model.getNumJoints(); ++i) {
      const JointStats& s = summary.getJointStats()[static_cast<size_t>(i)];
      r.max_speed = std::max(r.max_speed, s.max_speed);
      if (s.steps_at_lower) hits += (hits.empty() ? "" : ", ") + model.getJoint(i).name + " lower";
      if (s.steps_at_upper) hits += (hits.empty() ? "" : ", ") + model.getJoint(i).name + " upper";
    }
    r.limits_hit = hits.empty() ? "-" : hits;
    if (r.refused_steps) {
      r.limits_hit += "; " + std::to_string(r.refused_steps) + " refused inputs (zero wrench)";
    }

    recording.flush();
    if (waypoints) recording.writeWaypoints(waypoints->stream(), job.waypoint_tolerance);
    csv.finish();
    Sidecar info;
    info.job = job.name;
    info.defined_at = job.where;
    info.model_file = model_file;
    info.model_sha256 = model_sha;
    info.input = job.input;
    info.input_sha256 = input_sha;
    info.input_kind = path_job ? "target-path" : "wrench-log";
    info.interpolation = job.interpolation == Interpolation::kHold ? "hold" : "linear";
    info.dt_s = job.dt_s;
    info.q0 = loaded.q0;
    info.params = job.twin.params;
    info.X_HR = job.twin.X_HR;
    info.X_EF = job.twin.X_EF;
    info.settings = job.settings;
    for (const auto& f : staged) r.outputs.push_back(f->getPath());
    info.outputs.assign(r.outputs.begin(), r.outputs.end() - 1);  // those the sidecar vouches for
    info.output_sha256 = sha256HexOfFile(csv.getStagingPath());
    writeSidecarJson(sidecar.stream(), info, summary);
    std::vector<StagedFile*> data = {&csv};
    if (waypoints) data.push_back(waypoints);
    publishWithMarkerLast(data, sidecar, after_publish);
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
