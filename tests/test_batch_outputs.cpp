// Batch and haptictwin-run sizes, step counts and outputs (issue 13, docs/limits.md): durations
// that would need absurd step counts are refused before anything runs, long jobs stream, outputs
// are staged and published sidecar last, collisions and inputs as outputs are refused before any
// job, non-regular targets are never replaced, and a job whose engine failed steps fails.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "batch_outputs.hpp"
#include "failed_steps.hpp"
#include "fault_engine.hpp"
#include "haptictwin/engine/engine.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/util/step_count.hpp"
#include "node_app.hpp"
#include "sidecar.hpp"
#include "test_support.hpp"

#include "batch_test_files.hpp"  // after the others: merges with other branches

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using app::BatchJob;
using app::JobResult;

using test::tempDir;
using test::writeText;

const std::string kHeader = "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z\n";

std::string writeTourLog(const std::string& path, double seconds) {
  writeWrenchLogCsv(path, test::tourLog(seconds));
  return path;
}

using test::expectFailure;
using test::wrenchJob;

// Names in `dir` that are staging files.
std::vector<std::string> partials(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".haptictwin-partial-") != std::string::npos) {
      out.push_back(e.path().filename().string());
    }
  }
  return out;
}

// --- 1. Step counts and sizes. ---

TEST(BatchLimits, HugeNegativeAndNonFiniteTimesAreRefusedNamingTheValueAndTheLimit) {
  const std::string dir = tempDir("huge");
  const std::string limit = std::to_string(kMaxSteps);
  // Before: 4.3e14 s overflowed the recorder's rows x columns (SIGSEGV), 1e308 s was a
  // float-cast overflow, negative times a vector length error, 1e6 s bad_alloc.
  for (const std::string t : {"4.3e14", "1e308", "1e6"}) {
    writeText(dir + "/log.csv", kHeader + "0,0,0,0,0,0,0\n" + t + ",0,0,0,0,0,0\n");
    BatchJob j = wrenchJob(dir, "huge", dir + "/log.csv");
    expectFailure(j, {"log.csv: the last sample's time", limit});
  }
  // Negative times are refused by the reader (test_timed_csv), naming the line.
  writeText(dir + "/log.csv", kHeader + "-2,0,0,0,0,0,0\n-1,0,0,0,0,0,0\n");
  expectFailure(wrenchJob(dir, "huge", dir + "/log.csv"), {"log.csv:2: time -2 s is negative"});
  writeText(dir + "/path.csv", "time_s,x,y,z,roll,pitch,yaw\n0,0.3,0,0.5,3.14,0,0\n");
  for (const double settle : {1e300, -100.0}) {
    BatchJob j = wrenchJob(dir, "settle", dir + "/path.csv");
    j.kind = app::InputKind::kTargetPath;
    j.settle_s = settle;
    expectFailure(j, {"settle"});  // named as the key (checkJob) or with path.csv (countSteps)
  }
  BatchJob tiny = wrenchJob(dir, "tiny", writeTourLog(dir + "/tour.csv", 0.01));
  tiny.dt_s = 1e-300;  // before: ran one step and exited 0
  expectFailure(tiny, {tiny.where, "dt = 1e-300 s", "1e-06 s"});
}

// A job longer than the recorder's chunk (4096 rows) streams its CSV: the result is the same
// bytes as a whole in-memory recording of the same session.
TEST(BatchLimits, AStreamedTrajectoryIsTheSameAsAWholeRecording) {
  const std::string dir = tempDir("stream");
  const std::string log = writeTourLog(dir + "/log.csv", 5.0);
  const std::vector<TimedRow> rows = readTimedCsv(log, wrenchLogColumns());
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *model));
  TrajectoryRecorder whole(*model, rows.size() + 1);
  whole.record(twin, Vector6d::Zero());
  for (const TimedRow& r : rows) {
    const Vector6d w = Eigen::Map<const Vector6d>(r.values.data());
    twin.step(1e-3, w);
    whole.record(twin, w);
  }
  std::ostringstream expected;
  writeTrajectoryCsv(expected, whole);
  BatchJob j = wrenchJob(dir, "stream", log);
  j.waypoint_tolerance = 1e-4;  // rad: the q history is kept beside the stream
  const JobResult r = app::runBatchJob(j, nullptr);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_GT(whole.getNumRows(), 4096u);
  EXPECT_TRUE(test::readFile(j.output) == expected.str()) << "the streamed CSV differs";
  EXPECT_TRUE(app::sidecarVouchesFor(dir + "/stream.json", j.output));
  // Every waypoint is a row of the whole recording (time and q exactly), first and last kept.
  std::ifstream wp(dir + "/stream.waypoints.csv");
  std::string line;
  std::getline(wp, line);
  std::vector<double> times;
  std::size_t row = 0;
  while (std::getline(wp, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    while (row < whole.getNumRows() && whole.get(row, 0) < v[0]) ++row;
    ASSERT_LT(row, whole.getNumRows()) << line;
    for (int i = 0; i < model->getNumJoints(); ++i) {
      EXPECT_EQ(v[static_cast<size_t>(1 + i)], whole.get(row, 1 + i)) << line;
    }
    times.push_back(v[0]);
  }
  ASSERT_GE(times.size(), 2u);
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_EQ(times.back(), whole.get(whole.getNumRows() - 1, 0));
}

// --- 2. Output paths. ---

// Late: everything simulated and staged, then a target turns out unwritable (here a directory
// planted at the waypoints just before the publication). Every target is checked again before
// the old sidecar goes, so the old result stays whole. Before: the old sidecar was removed and
// the CSV replaced before the waypoints failed.
TEST(BatchOutputs, AJobFailingLateLeavesTheExistingResultUntouched) {
  const std::string dir = tempDir("late");
  BatchJob j = wrenchJob(dir, "keep", writeTourLog(dir + "/log.csv", 0.2));
  j.waypoint_tolerance = 0.01;
  ASSERT_TRUE(app::runBatchJob(j, nullptr).ok);
  const std::string old_csv = test::readFile(j.output),
                    old_json = test::readFile(dir + "/keep.json");
  j.twin.params.d_joint *= 2;  // another trajectory
  const std::string waypoints = dir + "/keep.waypoints.csv";
  const JobResult r = app::runBatchJob(j, nullptr, [&](const std::string& path) {
    if (!path.empty()) return;
    fs::remove(waypoints);
    fs::create_directories(waypoints);
  });
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("a directory"), std::string::npos) << r.error;
  EXPECT_TRUE(test::readFile(j.output) == old_csv) << "the old trajectory was replaced";
  ASSERT_TRUE(fs::exists(dir + "/keep.json")) << "the old sidecar was removed";
  EXPECT_TRUE(test::readFile(dir + "/keep.json") == old_json);
  EXPECT_TRUE(app::sidecarVouchesFor(dir + "/keep.json", j.output));
  EXPECT_TRUE(partials(dir).empty());
}

// The staging file is written through the descriptor that created it (O_EXCL | O_NOFOLLOW),
// and only that file is published: a symbolic link planted at the staging name while the job
// runs is neither written through nor renamed into place. Before: the link was published at
// the output path, pointing at the victim.
TEST(BatchOutputs, AStagingFileReplacedWhileWritingIsNotPublished) {
  const std::string dir = tempDir("swap");
  const std::string victim = dir + "/victim.txt", out = dir + "/out.csv";
  writeText(victim, "victim");
  StagedFile f(out);
  f.stream() << "data\n";
  fs::remove(f.getStagingPath());
  fs::create_symlink(victim, f.getStagingPath());
  f.stream() << "more\n";
  try {
    f.publish();
    ADD_FAILURE() << "a replaced staging file was published";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("was replaced"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::is_symlink(out)) << "a planted link was published";
  EXPECT_EQ(test::readFile(victim), "victim");
}

TEST(BatchOutputs, ASymlinkOrAFifoAtAnOutputIsRefusedAndKept) {
  const std::string dir = tempDir("special");
  const std::string log = writeTourLog(dir + "/log.csv", 0.05);
  writeText(dir + "/precious.csv", "precious");
  BatchJob link = wrenchJob(dir, "link", log);
  fs::create_symlink(dir + "/precious.csv", link.output);
  const JobResult r = app::runBatchJob(link, nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("a symbolic link"), std::string::npos) << r.error;
  EXPECT_TRUE(fs::is_symlink(link.output));
  EXPECT_EQ(test::readFile(dir + "/precious.csv"), "precious");

  BatchJob fifo = wrenchJob(dir, "fifo", log);
  ASSERT_EQ(::mkfifo((dir + "/fifo.json").c_str(), 0600), 0);  // its sidecar
  const JobResult f = app::runBatchJob(fifo, nullptr);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.error.find("a FIFO"), std::string::npos) << f.error;
  EXPECT_NE(f.error.find(fifo.where), std::string::npos) << f.error;
  EXPECT_TRUE(fs::is_fifo(dir + "/fifo.json"));
  EXPECT_FALSE(fs::exists(fifo.output));
}

TEST(BatchOutputs, CollidingOutputsAreRefusedBeforeAnyJobRuns) {
  const std::string dir = tempDir("collide");
  const std::string log = writeTourLog(dir + "/log.csv", 0.05);
  BatchJob a = wrenchJob(dir, "coll", log), b = wrenchJob(dir, "coll", log);
  b.where = "jobs.ini:9 [coll again]";
  BatchJob c = wrenchJob(dir, "coll", log);
  c.output = dir + "/coll";  // no .csv: its sidecar is coll.json, as a's
  c.where = "jobs.ini:14 [coll bare]";
  BatchJob d = wrenchJob(dir, "d", log);
  d.output = dir + "/sub/../coll.json";  // a's sidecar, spelled otherwise
  d.where = "jobs.ini:20 [d]";
  fs::create_directories(dir + "/sub");
  for (const BatchJob& other : {b, c, d}) {
    try {
      app::runBatchJobs({a, other}, {0, 1}, 1, nullptr, nullptr);
      ADD_FAILURE() << other.where << ": no collision reported";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(a.where), std::string::npos) << msg;
      EXPECT_NE(msg.find(other.where), std::string::npos) << msg;
      EXPECT_NE(msg.find("same file"), std::string::npos) << msg;
    }
    EXPECT_FALSE(fs::exists(a.output)) << "a job ran before the check";
  }
}

TEST(BatchOutputs, AnOutputThatIsAnInputIsRefusedUnderAnyName) {
  const std::string dir = tempDir("input");
  const std::string log = writeTourLog(dir + "/log.csv", 0.05);
  const std::string before = test::readFile(log);
  ASSERT_EQ(::link(log.c_str(), (dir + "/alias.csv").c_str()), 0);
  for (const std::string& out : {log, dir + "/./log.csv", dir + "/alias.csv"}) {
    BatchJob j = wrenchJob(dir, "self", log);
    j.output = out;
    const JobResult r = app::runBatchJob(j, nullptr);
    EXPECT_FALSE(r.ok) << out;
    EXPECT_NE(r.error.find("is the input of"), std::string::npos) << r.error;
  }
  // Another job's input or URDF is refused too.
  BatchJob a = wrenchJob(dir, "a", log), b = wrenchJob(dir, "b", log);
  b.twin.model.urdf = test::modelPath("scara");
  a.output = b.twin.model.urdf;
  EXPECT_THROW(app::runBatchJobs({a, b}, {0}, 1, nullptr, nullptr), std::runtime_error);
  EXPECT_EQ(test::readFile(log), before);
  EXPECT_EQ(test::readFile(dir + "/alias.csv"), before);
}

// The check keys outputs and inputs (n log n): at the manifest's limit of jobs it finishes in
// about a second. Pairwise (every output against every input, 2e10 comparisons here) it took
// minutes, before any job, in every shard: ctest's timeout is the bound. The last job's
// output, the first job's input, is still found.
TEST(BatchOutputs, TheOutputCheckAtTheJobLimitIsNotQuadratic) {
  const std::string dir = tempDir("many");
  std::vector<BatchJob> jobs(app::kMaxManifestJobs);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    jobs[i] = wrenchJob(dir, "j" + std::to_string(i), dir + "/in" + std::to_string(i) + ".csv");
  }
  EXPECT_NO_THROW(app::checkJobOutputs(jobs));
  jobs.back().output = jobs.front().input;
  try {
    app::checkJobOutputs(jobs);
    ADD_FAILURE() << "the last job's output, the first job's input, was not refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is the input of test [j0]"), std::string::npos)
        << e.what();
  }
}

// A kill -9 between the renames, done deterministically: the hook stops the job after the CSV
// is published. A reader then finds no sidecar vouching for that CSV (the old sidecar went
// first), so it cannot take the pair for a complete result.
TEST(BatchOutputs, APublicationCutBetweenTheRenamesIsRecognisableAsIncomplete) {
  const std::string dir = tempDir("cut");
  BatchJob j = wrenchJob(dir, "cut", writeTourLog(dir + "/log.csv", 0.1));
  ASSERT_TRUE(app::runBatchJob(j, nullptr).ok);
  ASSERT_TRUE(app::sidecarVouchesFor(dir + "/cut.json", j.output));
  j.twin.params.d_joint *= 2;  // another trajectory
  std::vector<std::string> published;
  const JobResult cut = app::runBatchJob(j, nullptr, [&](const std::string& path) {
    if (path.empty()) return;  // before the publication
    published.push_back(path);
    EXPECT_FALSE(fs::exists(dir + "/cut.json")) << "an old sidecar stands beside a new CSV";
    throw std::runtime_error("killed");
  });
  EXPECT_FALSE(cut.ok);
  ASSERT_EQ(published, std::vector<std::string>{j.output});
  EXPECT_TRUE(fs::exists(j.output));
  EXPECT_FALSE(app::sidecarVouchesFor(dir + "/cut.json", j.output));
  EXPECT_TRUE(partials(dir).empty()) << "the staged sidecar was left behind";
  ASSERT_TRUE(app::runBatchJob(j, nullptr).ok);  // a rerun completes the publication
  EXPECT_TRUE(app::sidecarVouchesFor(dir + "/cut.json", j.output));
  writeText(j.output, test::readFile(j.output) + "1,2,3\n");  // a CSV changed since
  EXPECT_FALSE(app::sidecarVouchesFor(dir + "/cut.json", j.output));
}

pid_t deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;  // reaped: no process has this id until the kernel reuses it
}

TEST(BatchOutputs, LeftoversOfDeadProcessesAreRemovedAndReported) {
  const std::string dir = tempDir("leftovers");
  BatchJob j = wrenchJob(dir, "left", writeTourLog(dir + "/log.csv", 0.05));
  const std::string dead =
      dir + "/.left.csv.haptictwin-partial-" + std::to_string(deadPid()) + "-0";
  const std::string dead_json =
      dir + "/.left.json.haptictwin-partial-" + std::to_string(deadPid()) + "-3";
  const std::string old_style = dir + "/left.csv.tmp." + std::to_string(deadPid()) + ".0";
  const std::string alive = dir + "/.left.csv.haptictwin-partial-1-0";  // init is running
  // A user's files that only look like the old staging name: kept (strtol read "1x" as pid 1...
  // and "<pid>" alone as a staging file).
  const std::string dead_pid = std::to_string(deadPid());
  const std::vector<std::string> users = {
      dir + "/left.csv.tmp.1",
      dir + "/left.csv.tmp.1x",
      dir + "/left.csv.tmp." + dead_pid,
      dir + "/left.csv.tmp." + dead_pid + ".1x",
      dir + "/left.csv.tmp." + dead_pid + "x.0",
      dir + "/.left.csv.haptictwin-partial-" + dead_pid + "-0x"};
  for (const std::string& f : users) writeText(f, "mine");
  for (const std::string& f : {dead, dead_json, old_style, alive}) writeText(f, "partial");
  const JobResult r = app::runBatchJob(j, nullptr);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_json));
  EXPECT_FALSE(fs::exists(old_style));
  EXPECT_TRUE(fs::exists(alive));
  for (const std::string& f : users) EXPECT_TRUE(fs::exists(f)) << f << " was removed";
  ASSERT_EQ(r.notes.size(), 3u);
  for (const std::string& n : r.notes) {
    EXPECT_NE(n.find("no longer running"), std::string::npos) << n;
  }
}

// --- 3. A twin that failed steps or refused inputs. ---

// I_other = 1e-5 kg m^2 at 1 kHz is beyond the explicit step's stability bound: the engines
// diverge and fail steps (measured: the first near t = 1.5 s). Before: exit 0 and the
// trajectory written over the old one.
TEST(BatchTwinHealth, ADtBeyondTheStableStepIsRefusedBeforeRunningAndPublishesNothing) {
  // I_other = 1e-5 at 1 kHz diverged to 1e200 rad/s before issue 13; the twin's stable step
  // (Twin::checkTimeStep) now refuses the job before its first step.
  const std::string dir = tempDir("unstable");
  BatchJob j = wrenchJob(dir, "unstable", writeTourLog(dir + "/log.csv", 2.0));
  j.twin.params.I_other_kgm2 = 1e-5;
  writeText(j.output, "old trajectory");
  const JobResult r = app::runBatchJob(j, nullptr);
  EXPECT_FALSE(r.ok);
  // The report prefixes the job's where (haptictwin-batch printed it twice); the options to
  // change are the manifest's keys.
  EXPECT_EQ(r.error.rfind("dt: time step dt = ", 0), 0u) << r.error;
  EXPECT_EQ(r.error.find(j.where), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("use dt "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("raise the artificial inertia (I-main 0.03 kg m^2, I-other 1e-05 kg m^2, "
                         "m-main 30 kg, m-other 6 kg)"),
            std::string::npos)
      << r.error;
  EXPECT_NE(r.error.find("exceeds the stable time step"), std::string::npos) << r.error;
  EXPECT_EQ(r.steps, 0u);
  EXPECT_TRUE(test::readFile(j.output) == "old trajectory") << "the old result was replaced";
  EXPECT_FALSE(fs::exists(dir + "/unstable.json"));
}

TEST(BatchTwinHealth, FailedEngineStepsAreNamedWithTheirCountAndFirstTime) {
  // No input reaches a failed step any more (stable step, guards), so the batch job's and
  // haptictwin-run's refusal is checked on a twin whose engine is made to fail.
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  auto fault = std::make_unique<test::FaultEngine>(makeSimbodyEngine(model, TwinParameters{}));
  test::FaultEngine& faults = *fault;
  Twin twin(model, std::move(fault), TwinPlacement{});
  app::FailedStepWatch watch(twin);
  for (int k = 0; k < 20; ++k) {
    if (k == 7) faults.failNextSteps(2);
    const double t = twin.getTime();
    twin.step(1e-3, Vector6d::Zero());
    watch.afterStep(t);
    if (k < 7) {
      EXPECT_NO_THROW(watch.check("job", static_cast<std::uint64_t>(k) + 1));
    }
  }
  try {
    watch.check("job", 20);
    FAIL() << "failed steps were not reported";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("job: the simbody engine failed 2 of 20 steps"), std::string::npos) << m;
    EXPECT_NE(m.find("t = 0.007"), std::string::npos) << m;
  }
}

TEST(BatchTwinHealth, RefusedInputsAreCountedAndReported) {
  const std::string dir = tempDir("refused");
  // 1e4 N is above the default force limit (TwinParameters::max_force_N): refused, zero applied.
  writeText(dir + "/log.csv", kHeader + "0,0,0,0,0,0,0\n0.01,10000,0,0,0,0,0\n0.02,0,0,0,0,0,0\n");
  const JobResult r = app::runBatchJob(wrenchJob(dir, "refused", dir + "/log.csv"), nullptr);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.refused_steps, 10u);  // the steps from t = 0.01 s to 0.019 s hold that sample
  EXPECT_NE(r.limits_hit.find("10 refused inputs"), std::string::npos) << r.limits_hit;
}

// docs/batch.md's manifest writes out/...: the missing directories are created by the up-front
// check, once every output passed it, so a job never fails after simulating for want of one.
TEST(OutputDirectories, MissingOutputDirectoriesAreCreatedBeforeAnyJobRuns) {
  const std::string dir = tempDir("mkdirs");
  const std::string log = writeTourLog(dir + "/log.csv", 0.05);
  BatchJob a = wrenchJob(dir + "/out/deep", "a", log), b = wrenchJob(dir + "/out", "b", log);
  b.waypoint_tolerance = 0.01;
  const std::vector<JobResult> r = app::runBatchJobs({a, b}, {0, 1}, 1, nullptr, nullptr);
  for (const JobResult& one : r) EXPECT_TRUE(one.ok) << one.error;
  EXPECT_TRUE(fs::is_regular_file(a.output));
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/b.waypoints.csv"));
  // A refused manifest creates nothing: the check of every output comes first.
  BatchJob c = wrenchJob(dir + "/never", "c", log), d = wrenchJob(dir + "/never", "c", log);
  EXPECT_THROW(app::checkJobOutputs({c, d}), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir + "/never"));
}

// A directory that cannot be created stops the run before any job, naming the job, the output,
// the directory and the reason; the other jobs' outputs are not written.
TEST(OutputDirectories, AnOutputDirectoryThatCannotBeCreatedIsRefusedBeforeAnyJobRuns) {
  const std::string dir = tempDir("nomkdir");
  const std::string log = writeTourLog(dir + "/log.csv", 0.05);
  writeText(dir + "/file", "a regular file where a directory is expected\n");
  fs::create_symlink("loop", dir + "/loop");  // a symbolic link to itself
  struct Case {
    std::string parent, reason;
  };
  std::vector<Case> cases = {{dir + "/file/sub", "Not a directory"},
                             {dir + "/loop/sub", "Too many levels of symbolic links"}};
  if (::geteuid() != 0) {  // root may write anywhere: no permission can be refused to it
    fs::create_directories(dir + "/locked");
    fs::permissions(dir + "/locked", fs::perms::owner_read | fs::perms::owner_exec);
    cases.push_back({dir + "/locked/sub", "Permission denied"});
  }
  for (const Case& c : cases) {
    const BatchJob good = wrenchJob(dir, "good", log), bad = wrenchJob(c.parent, "bad", log);
    try {
      app::runBatchJobs({good, bad}, {0, 1}, 1, nullptr, nullptr);
      ADD_FAILURE() << c.parent << ": not refused";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      for (const std::string& needle : {bad.where + ": trajectory: " + bad.output,
                                        "cannot create its directory " + c.parent, c.reason}) {
        EXPECT_NE(msg.find(needle), std::string::npos) << needle << " not in: " << msg;
      }
    }
    EXPECT_FALSE(fs::exists(good.output)) << "a job ran before the check";
  }
  std::error_code absent;  // created only when not root
  fs::permissions(dir + "/locked", fs::perms::owner_all, fs::perm_options::add, absent);
}

// The node creates its --output's directory once its options and its twin passed, and refuses
// one that cannot be created naming the option. Before: parseNodeOptions created it, so a twin
// refused by runNode (--rate below the twin's step, a --q0 outside the limits) left it behind.
TEST(OutputDirectories, TheNodeCreatesItsOutputDirectoryOrNamesTheOption) {
  const std::string dir = tempDir("nodemkdir");
  writeText(dir + "/file", "x\n");
  // The node's session for `args` (a 0.02 s simulated one): its exit code, or what it threw.
  const auto run = [](const std::vector<std::string>& args) -> std::string {
    std::vector<std::string> all = {"haptictwin-node", "--duration", "0.02", "--realtime", "false"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<const char*> argv;
    for (const std::string& a : all) argv.push_back(a.c_str());
    app::NodeOptions o;
    std::ostringstream out;
    try {
      if (!app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out)) return "help";
      const std::atomic<bool> stop{false};
      return "exit " + std::to_string(app::runNode(o, stop, out).exit_code);
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  EXPECT_EQ(run({"--output", dir + "/sessions/live.csv"}), "exit 0");
  EXPECT_TRUE(fs::is_regular_file(dir + "/sessions/live.csv"));
  for (const auto& refused : std::vector<std::vector<std::string>>{
           {"--rate", "10", "--cutoff", "0"},  // runNode's refusal, not the filter's
           {"--rate", "100", "--cutoff", "0"},
           {"--q0", "9,0,0,-1,0,1,0"}}) {
    std::vector<std::string> args = refused;
    args.insert(args.end(), {"--output", dir + "/refused/live.csv"});
    EXPECT_NE(run(args).rfind("exit", 0), 0u) << refused[0] << " " << refused[1] << ": ran";
    EXPECT_FALSE(fs::exists(dir + "/refused")) << "created for a refused " << refused[0];
  }
  const std::string msg = run({"--output", dir + "/file/live.csv"});
  EXPECT_EQ(msg.rfind("--output: " + dir + "/file/live.csv: cannot create its directory", 0), 0u)
      << msg;
  EXPECT_NE(msg.find("Not a directory"), std::string::npos) << msg;
}

}  // namespace
}  // namespace haptictwin
