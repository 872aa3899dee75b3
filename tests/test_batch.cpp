// Batch offline trajectory generation: inputs, bad input (each a test, each naming file:line),
// atomic outputs, determinism across thread counts, exact replay of a recorded session, target
// paths that are and are not reachable.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/program/waypoint_reduction.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/util/sha256.hpp"
#include "test_support.hpp"

#include "batch_test_files.hpp"  // after the others: merges with other branches

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using app::BatchJob;
using app::JobResult;

using test::tempDir;
using test::tourLog;
using test::writeText;

using test::expectFailure;
using test::wrenchJob;

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(std::string(1000, 'a')),
            "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

// The bytes a reader pulls through HashingInput are hashed as they are read (a 2 MB stream, so
// several 64 KiB refills), and what the reader left is hashed by finishHex: the digest is the
// whole stream's, from one read.
TEST(Sha256, HashingInputHashesTheBytesAReaderReads) {
  std::string text;
  for (int i = 0; text.size() < 2'000'000; ++i) text += std::to_string(i) + ",";
  std::istringstream source(text);
  HashingInput hashed(*source.rdbuf());
  std::istream in(&hashed);
  std::string first;
  std::getline(in, first, ',');
  EXPECT_EQ(first, "0");
  EXPECT_EQ(hashed.finishHex(), sha256Hex(text));
}

TEST(Batch, ReplayingARecordedSessionReproducesItsTrajectoryExactly) {
  const std::string dir = tempDir("replay");
  // The session, as haptictwin-run runs it.
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *model));
  const std::vector<TimedRow> log = tourLog(3.0);
  std::vector<Eigen::VectorXd> q_session;
  for (const TimedRow& r : log) {
    twin.step(1e-3, Eigen::Map<const Vector6d>(r.values.data()));
    q_session.push_back(twin.getQ());
  }
  writeWrenchLogCsv(dir + "/log.csv", log);
  const JobResult r = app::runBatchJob(wrenchJob(dir, "replay", dir + "/log.csv"), nullptr);
  ASSERT_TRUE(r.ok) << r.error;
  std::ifstream in(dir + "/replay.csv");
  std::string line;
  std::getline(in, line);  // header
  std::getline(in, line);  // t = 0, the start
  for (size_t k = 0; k < q_session.size(); ++k) {
    ASSERT_TRUE(std::getline(in, line)) << "row " << k;
    std::istringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');  // time
    for (int i = 0; i < model->getNumJoints(); ++i) {
      std::getline(cells, cell, ',');
      ASSERT_EQ(std::strtod(cell.c_str(), nullptr), q_session[k][i])
          << "row " << k << " joint " << i;
    }
  }
  EXPECT_FALSE(std::getline(in, line)) << "extra rows";
  EXPECT_EQ(r.steps, q_session.size());
  // Sidecar: model hash, parameters, limits, timing.
  const Json json = Json::parse(test::readFile(dir + "/replay.json"));
  EXPECT_EQ(json.at("model_sha256"), sha256Hex(getBuiltinModel("panda").urdf));
  EXPECT_EQ(json.at("input_sha256"), sha256HexOfFile(dir + "/log.csv"));
  EXPECT_EQ(json.at("parameters").at("m_main_kg"), 30.0);
  EXPECT_TRUE(json.at("summary").at("wall_time_s").is_number());
  for (const Json& joint : json.at("summary").at("joints")) {
    EXPECT_TRUE(joint.at("steps_at_upper").is_number_unsigned()) << joint;
  }
}

TEST(Batch, ResultsAreBitIdenticalWhateverTheThreadCount) {
  std::vector<std::string> outputs_by_threads[3];
  const unsigned thread_counts[3] = {1, 2, 3};
  const std::string input_dir = tempDir("det-input");
  writeWrenchLogCsv(input_dir + "/log.csv", tourLog(1.5));
  for (int t = 0; t < 3; ++t) {
    const std::string dir = tempDir("det-" + std::to_string(t));
    std::vector<BatchJob> jobs;
    for (const char* model : {"panda", "scara", "excavator", "ur16e", "panda"}) {
      BatchJob j =
          wrenchJob(dir, std::string(model) + std::to_string(jobs.size()), input_dir + "/log.csv");
      j.twin.model.builtin = model;
      if (jobs.size() == 4) j.twin.engine = EngineKind::kReference;
      jobs.push_back(j);
    }
    const auto results = app::runBatchJobs(jobs, app::selectShard(jobs.size(), 0, 1),
                                           thread_counts[t], nullptr, nullptr);
    for (size_t j = 0; j < jobs.size(); ++j) {
      ASSERT_TRUE(results[j].ok) << results[j].error;
      outputs_by_threads[t].push_back(test::readFile(jobs[j].output));
    }
  }
  EXPECT_EQ(outputs_by_threads[0], outputs_by_threads[1]);
  EXPECT_EQ(outputs_by_threads[0], outputs_by_threads[2]);
}

TEST(Batch, ShardsSplitTheJobsRoundRobin) {
  EXPECT_EQ(app::selectShard(7, 1, 3), (std::vector<std::size_t>{1, 4}));
  EXPECT_EQ(app::selectShard(7, 0, 1).size(), 7u);
  EXPECT_THROW(app::selectShard(7, 3, 3), std::invalid_argument);
}

TEST(Batch, WaypointsStayWithinTheTolerance) {
  std::vector<double> t;
  std::vector<std::vector<double>> q;
  std::vector<double> q_flat;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(k * 1e-3);
    q.push_back({std::sin(6.0 * k * 1e-3), 0.5 * k * 1e-3});
    q_flat.insert(q_flat.end(), q.back().begin(), q.back().end());
  }
  const std::vector<std::size_t> kept = reduceWaypoints(t, q_flat, 2, 1e-3);
  ASSERT_GE(kept.size(), 3u);
  EXPECT_LT(kept.size(), 100u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), 1000u);
  for (size_t s = 0; s + 1 < kept.size(); ++s) {  // every dropped point within tolerance
    for (size_t i = kept[s] + 1; i < kept[s + 1]; ++i) {
      const double a = (t[i] - t[kept[s]]) / (t[kept[s + 1]] - t[kept[s]]);
      for (int j = 0; j < 2; ++j) {
        EXPECT_LE(std::abs(q[i][j] - ((1 - a) * q[kept[s]][j] + a * q[kept[s + 1]][j])), 1e-3);
      }
    }
  }
}

// --- Bad input: each fails precisely, leaves nothing, and the other jobs still complete. ---

std::string header() {
  return "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z\n";
}

TEST(BatchBadInput, EachCaseIsNamedAndTheOtherJobsComplete) {
  const std::string dir = tempDir("bad");
  struct Case {
    std::string name, text;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases = {
      {"missing_column",
       "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y\n0,1,2,3,4,5\n",
       {"missing_column.csv:1:", "missing column 'm_F_H_z'"}},
      {"extra_column",
       "time_s,f_F_H_x,f_F_H_y,f_F_H_z,m_F_H_x,m_F_H_y,m_F_H_z,foo\n",
       {"extra_column.csv:1:", "unexpected column 'foo'"}},
      {"nan",
       header() + "0,0,0,0,0,0,0\n0.001,1,nan,0,0,0,0\n",
       {"nan.csv:3:", "column 'f_F_H_y'", "not finite"}},
      {"inf", header() + "0,0,0,0,0,0,inf\n", {"inf.csv:2:", "column 'm_F_H_z'", "not finite"}},
      {"not_a_number",
       header() + "0,0,0,zero,0,0,0\n",
       {"not_a_number.csv:2:", "'zero' is not a number"}},
      {"backwards",
       header() + "0,0,0,0,0,0,0\n0.002,0,0,0,0,0,0\n0.001,0,0,0,0,0,0\n",
       {"backwards.csv:4:", "goes backwards"}},
      {"duplicate",
       header() + "0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0\n0.001,0,0,0,0,0,0\n",
       {"duplicate.csv:4:", "duplicated timestamp 0.001"}},
      {"empty", "", {"empty.csv", "empty file"}},
      {"header_only", header(), {"header_only.csv", "no data rows"}},
      {"short_row", header() + "0,0,0,0\n", {"short_row.csv:2:", "4 fields, expected 7"}},
  };
  std::vector<BatchJob> jobs;
  writeWrenchLogCsv(dir + "/good.csv", tourLog(0.5));
  for (const Case& c : cases) {
    writeText(dir + "/" + c.name + ".csv", c.text);
    jobs.push_back(wrenchJob(dir + "/out", c.name, dir + "/" + c.name + ".csv"));
    jobs.push_back(wrenchJob(dir + "/out", c.name + "_good", dir + "/good.csv"));
  }
  fs::create_directories(dir + "/out");
  const auto results =
      app::runBatchJobs(jobs, app::selectShard(jobs.size(), 0, 1), 2, nullptr, nullptr);
  for (size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE(cases[k].name);
    const JobResult& bad = results[2 * k];
    EXPECT_FALSE(bad.ok);
    for (const std::string& n : cases[k].needles) {
      EXPECT_NE(bad.error.find(n), std::string::npos) << "'" << n << "' not in: " << bad.error;
    }
    EXPECT_FALSE(fs::exists(jobs[2 * k].output));
    EXPECT_TRUE(results[2 * k + 1].ok) << results[2 * k + 1].error;
    EXPECT_TRUE(fs::exists(jobs[2 * k + 1].output));
  }
}

TEST(BatchBadInput, UnknownLinkInitialQOutsideLimitsAndBadUrdf) {
  const std::string dir = tempDir("bad-model");
  writeWrenchLogCsv(dir + "/good.csv", tourLog(0.2));
  BatchJob tip = wrenchJob(dir, "tip", dir + "/good.csv");
  tip.twin.model.urdf = test::modelPath("panda");
  tip.twin.model.tip = "panda_link99";
  expectFailure(tip, {"panda.urdf", "tip link 'panda_link99'"});

  BatchJob q0 = wrenchJob(dir, "q0", dir + "/good.csv");
  q0.twin.model.q0 = "0,0,0,0.5,0,1,0";
  expectFailure(q0, {"joint 'panda_joint4': initial position 0.5 is outside its limits [-3.0718, "
                     "-0.0698]: give a --q0 inside the limits, or add --clamp-initial to start on "
                     "the nearest limit (in a --config file or a manifest: clamp-initial = true)"});

  writeText(dir + "/broken.urdf", "<robot name='x'><link name='a'></robot>");
  BatchJob urdf = wrenchJob(dir, "urdf", dir + "/good.csv");
  urdf.twin.model.urdf = dir + "/broken.urdf";
  expectFailure(urdf, {"broken.urdf:", "malformed XML"});

  BatchJob missing = wrenchJob(dir, "missing", dir + "/good.csv");
  missing.twin.model.urdf = dir + "/nope.urdf";
  expectFailure(missing, {"nope.urdf: no such file (expected a URDF file)"});
}

// The app names its option and manifest key (the library only the kinds).
TEST(BatchBadInput, AnInputOfTheOtherKindSaysWhichKindToGive) {
  const std::string dir = tempDir("kind");
  writeText(dir + "/path.csv", "time_s,x,y,z,roll,pitch,yaw\n0,0.3,0,0.5,0,0,0\n");
  expectFailure(wrenchJob(dir, "as_log", dir + "/path.csv"),
                {dir + "/path.csv:1: this is a target path (time_s,x,y,z,roll,pitch,yaw), read as "
                       "a wrench log: add --kind target-path (manifest: kind = target-path)"});
  writeWrenchLogCsv(dir + "/log.csv", tourLog(0.2));
  BatchJob as_path = wrenchJob(dir, "as_path", dir + "/log.csv");
  as_path.kind = app::InputKind::kTargetPath;
  expectFailure(as_path, {"log.csv:1: this is a wrench log (",
                          "), read as a target path: use --kind wrench-log, the default "
                          "(manifest: kind = wrench-log)"});
}

TEST(BatchBadInput, UnwritableOutputDirectoryLeavesNothing) {
  const std::string dir = tempDir("unwritable");
  writeWrenchLogCsv(dir + "/good.csv", tourLog(0.2));
  // A missing directory is created (issue 22): one under a regular file cannot be.
  writeText(dir + "/file", "a file\n");
  BatchJob job = wrenchJob(dir + "/file/sub", "out", dir + "/good.csv");
  expectFailure(job, {dir + "/file/sub/out.csv", "cannot create its directory", "Not a directory"});
  // Before: a dangling link on the way read "cannot create its directory ... (File exists)".
  fs::create_symlink(dir + "/gone", dir + "/dangl");
  job = wrenchJob(dir + "/dangl/sub", "out", dir + "/good.csv");
  expectFailure(job, {dir + "/dangl/sub/out.csv: cannot create its directory " + dir +
                      "/dangl/sub: its directory " + dir + "/dangl is a symbolic link to '" + dir +
                      "/gone', which does not exist (a dangling link): create its target"});
}

// A missing wrench log says how to make one (the README's batch example replays one).
TEST(BatchBadInput, AMissingWrenchLogSaysHowToRecordOne) {
  const std::string dir = tempDir("nolog");
  expectFailure(wrenchJob(dir, "a", dir + "/session_wrench.csv"),
                {dir + "/session_wrench.csv: no such file (expected a wrench log CSV): record one "
                       "with haptictwin-run --wrench-log FILE (or use the node's "
                       "<stem>.wrench.csv)"});
}

TEST(BatchBadInput, AFailedJobLeavesAnExistingOutputUntouched) {
  const std::string dir = tempDir("untouched");
  writeText(dir + "/bad.csv", header() + "0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n");
  BatchJob job = wrenchJob(dir, "keep", dir + "/bad.csv");
  writeText(job.output, "old trajectory");
  EXPECT_FALSE(app::runBatchJob(job, nullptr).ok);
  EXPECT_EQ(test::readFile(job.output), "old trajectory");
}

TEST(BatchManifest, ParsesJobsAndNamesErrorsByLine) {
  const std::string dir = tempDir("manifest");
  writeText(dir + "/jobs.ini",
            "# two jobs\n[first]\nmodel = scara\ninput = a.csv\noutput = a_out.csv\n"
            "d-cart-p = 25\n\n[second]\ninput = b.csv\noutput = b_out.csv\nkind = target-path\n");
  const std::vector<BatchJob> jobs = app::readManifest(dir + "/jobs.ini");
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].twin.model.builtin, "scara");
  EXPECT_DOUBLE_EQ(jobs[0].twin.params.d_cart_p_Nspm, 25.0);
  EXPECT_EQ(jobs[1].kind, app::InputKind::kTargetPath);
  EXPECT_NE(jobs[1].where.find("jobs.ini:8"), std::string::npos) << jobs[1].where;

  writeText(dir + "/bad_key.ini", "[j]\ninput = a.csv\nspeed = 3\n");
  try {
    app::readManifest(dir + "/bad_key.ini");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_key.ini:3 [j]: unknown key 'speed'"),
              std::string::npos)
        << e.what();
  }
  writeText(dir + "/no_output.ini", "[j]\ninput = a.csv\n");
  EXPECT_THROW(app::readManifest(dir + "/no_output.ini"), std::runtime_error);
  writeText(dir + "/bad_value.ini", "[j]\ninput = a.csv\noutput = b.csv\ndt = fast\n");
  try {
    app::readManifest(dir + "/bad_value.ini");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_value.ini:4 [j]: dt = fast"), std::string::npos)
        << e.what();
  }
}

// --- Target paths on the Panda. ---

std::string poseRow(double t, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d rpy = X.linear().eulerAngles(2, 1, 0);  // yaw, pitch, roll
  std::ostringstream s;
  s.precision(17);
  s << t << "," << X.translation().x() << "," << X.translation().y() << "," << X.translation().z()
    << "," << rpy[2] << "," << rpy[1] << "," << rpy[0] << "\n";
  return s.str();
}

JobResult runPathJob(const std::string& dir, const std::string& path_text, BatchJob* job_out) {
  writeText(dir + "/path.csv", "time_s,x,y,z,roll,pitch,yaw\n" + path_text);
  BatchJob job = wrenchJob(dir, "path_out", dir + "/path.csv");  // not over its own input
  job.kind = app::InputKind::kTargetPath;
  job.settle_s = 12.0;
  *job_out = job;
  return app::runBatchJob(job, nullptr);
}

// The last row of a trajectory CSV, by column name.
std::map<std::string, double> lastRow(const std::string& csv) {
  std::ifstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line)) last = line;
  std::map<std::string, double> row;
  std::istringstream h(header), v(last);
  std::string name, cell;
  while (std::getline(h, name, ',') && std::getline(v, cell, ',')) row[name] = std::stod(cell);
  return row;
}

TEST(BatchTargetPath, ReachableTargetIsReachedAndTheArmRests) {
  const std::string dir = tempDir("reachable");
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  const Eigen::VectorXd home = getHomeConfiguration(getBuiltinModel("panda"), *model);
  Eigen::VectorXd q_goal = home;
  q_goal[0] += 0.4;
  q_goal[1] += 0.2;
  q_goal[3] += 0.3;
  const Eigen::Isometry3d X_start = model->calcX_RE(home), X_goal = model->calcX_RE(q_goal);
  BatchJob job;
  const JobResult r = runPathJob(dir, poseRow(0.0, X_start) + poseRow(3.0, X_goal), &job);
  ASSERT_TRUE(r.ok) << r.error;
  const auto row = lastRow(job.output);
  const Eigen::Vector3d p(row.at("p_RE_x"), row.at("p_RE_y"), row.at("p_RE_z"));
  const Eigen::Quaterniond quat(row.at("quat_RE_w"), row.at("quat_RE_x"), row.at("quat_RE_y"),
                                row.at("quat_RE_z"));
  std::cout << "[ measure  ] reachable target: end error "
            << (p - X_goal.translation()).norm() * 1e3 << " mm, "
            << Eigen::AngleAxisd(quat.toRotationMatrix().transpose() * X_goal.linear()).angle()
            << " rad\n";
  EXPECT_LT((p - X_goal.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(quat.toRotationMatrix().transpose() * X_goal.linear()).angle(), 5e-3);
  double speed = 0.0;
  for (const Joint& j : model->getJoints())
    speed = std::max(speed, std::abs(row.at("qd_" + j.name)));
  EXPECT_LT(speed, 1e-3);
}

TEST(BatchTargetPath, UnreachableTargetLeavesTheArmStretchedTowardsItAtRest) {
  const std::string dir = tempDir("unreachable");
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  const Eigen::Isometry3d X_start =
      model->calcX_RE(getHomeConfiguration(getBuiltinModel("panda"), *model));
  Eigen::Isometry3d X_far = X_start;
  X_far.translation() << 0.0, 0.0, 3.0;  // 3 m up: the Panda reaches about 1.2 m
  BatchJob job;
  const JobResult r = runPathJob(dir, poseRow(0.0, X_start) + poseRow(3.0, X_far), &job);
  ASSERT_TRUE(r.ok) << r.error;
  const auto row = lastRow(job.output);
  double speed = 0.0, violation = 0.0;
  for (const Joint& j : model->getJoints()) {
    speed = std::max(speed, std::abs(row.at("qd_" + j.name)));
    const double q = row.at("q_" + j.name);
    violation = std::max({violation, q - j.upper, j.lower - q});
  }
  std::cout << "[ measure  ] unreachable target: E ends at z = " << row.at("p_RE_z") << " m, speed "
            << speed << ", limits hit: " << r.limits_hit << "\n";
  // Stretched up towards the target, as far as the chain and its limits allow (measured: E ends
  // 1.28 m up, the stretched Panda's reach), close above the base, and at rest.
  EXPECT_GT(row.at("p_RE_z"), 1.15);
  EXPECT_LT(std::hypot(row.at("p_RE_x"), row.at("p_RE_y")), 0.15);
  EXPECT_LT(speed, 1e-3);
  EXPECT_LE(violation, 1e-9);
}

}  // namespace
}  // namespace haptictwin
