// haptictwin-batch --skip-done (docs/batch.md, "Reports, merging and resuming"): a job whose
// published outputs are complete and describe it is not run again, and nothing of it is
// rewritten; a changed setting, a missing CSV, a changed input or a torn pair runs it again, with
// a note saying why.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "batch_manifest.hpp"
#include "haptictwin/util/sha256.hpp"
#include "job_done.hpp"
#include "sidecar.hpp"

#include "batch_tool_run.hpp"  // after the others: merges with other branches

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using test::fileState;
using test::FileState;
using test::readJson;
using test::runBatchTool;
using test::writeText;

class BatchSkipDone : public ::testing::Test {
 protected:
  // j0, j1, j2 replay a.csv, j3 replays b.csv; all run once.
  void SetUp() override {
    dir_ = test::tempDir("batch-skip-done");
    test::writeTinyLog(path("a.csv"));
    test::writeTinyLog(path("b.csv"), 2.0);
    writeText(path("jobs.ini"), test::tinyManifest(4, {"a.csv", "a.csv", "a.csv", "b.csv"}));
    const test::ToolRun first = runBatchTool(dir_, {"--manifest", "jobs.ini"});
    ASSERT_EQ(first.exit_code, 0) << first.err;
    before_ = states();
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  // Every output's identity, by job.
  std::vector<std::pair<FileState, FileState>> states() const {
    std::vector<std::pair<FileState, FileState>> out;
    for (int i = 0; i < 4; ++i) {
      const std::string stem = path("out/j" + std::to_string(i));
      out.emplace_back(fileState(stem + ".csv"), fileState(stem + ".json"));
    }
    return out;
  }
  test::ToolRun skipDone() {
    return runBatchTool(dir_, {"--manifest", "jobs.ini", "--skip-done", "--report", "r.json"});
  }
  // The jobs that ran: their outputs were published anew; the others' are untouched.
  std::vector<int> rewritten() const {
    const auto now = states();
    std::vector<int> out;
    for (int i = 0; i < 4; ++i) {
      const auto& [csv, json] = now[static_cast<std::size_t>(i)];
      const auto& [csv0, json0] = before_[static_cast<std::size_t>(i)];
      if (!(csv == csv0) || !(json == json0)) out.push_back(i);
    }
    return out;
  }
  std::vector<std::string> reportStatuses() const {
    std::vector<std::string> out;
    const Json report = readJson(path("r.json"));
    for (const Json& x : report["results"]) out.push_back(x["status"]);
    return out;
  }
  std::string dir_;
  std::vector<std::pair<FileState, FileState>> before_;
};

TEST_F(BatchSkipDone, SecondRunSkipsEveryJobAndRewritesNothing) {
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rewritten(), std::vector<int>{});
  EXPECT_EQ(reportStatuses(), std::vector<std::string>(4, "done"));
  EXPECT_EQ(r.err, "") << "a job ran or was noted";  // each job run prints a progress line
  for (int i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i);
    const std::size_t at = r.out.find("\nj" + n + " ");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_NE(r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1).find(" done "),
              std::string::npos)
        << r.out;
  }
  EXPECT_NE(r.out.find("4 of 4 jobs ok, 4 of them done before"), std::string::npos) << r.out;
  // Its figures are its sidecar's.
  const Json report = readJson(path("r.json"));
  const Json sidecar = readJson(path("out/j1.json"));
  EXPECT_EQ(report["results"][1]["steps"], sidecar["summary"]["steps"]);
  EXPECT_EQ(report["results"][1]["output_sha256"], sidecar["output_sha256"]);
  EXPECT_EQ(report["skip_done"], true);
}

TEST_F(BatchSkipDone, ChangedSettingRunsOnlyThatJobNamingTheKey) {
  writeText(path("jobs.ini"), test::tinyManifest(4, {"a.csv", "a.csv", "a.csv", "b.csv"}) +
                                  "[j4]\ninput = a.csv\noutput = out/j4.csv\n");
  std::string text = test::readFile(path("jobs.ini"));
  text.replace(text.find("output = out/j1.csv\n"), 20, "output = out/j1.csv\nd-cart-p = 25\n");
  writeText(path("jobs.ini"), text);
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rewritten(), std::vector<int>{1});
  EXPECT_NE(r.err.find("note: jobs.ini:6 [j1]: re-running: its sidecar records no d-cart-p, the "
                       "manifest d-cart-p = 25"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("note: jobs.ini:22 [j4]: re-running: no sidecar"), std::string::npos)
      << r.err;
  EXPECT_EQ(reportStatuses(), std::vector<std::string>({"done", "ok", "done", "done", "ok"}));
  // Now the sidecar records 25: a value changed is named with both values.
  text.replace(text.find("d-cart-p = 25"), 13, "d-cart-p = 30");
  writeText(path("jobs.ini"), text);
  const test::ToolRun again = skipDone();
  EXPECT_NE(again.err.find("[j1]: re-running: its sidecar records d-cart-p = 25, the manifest 30"),
            std::string::npos)
      << again.err;
}

TEST_F(BatchSkipDone, DeletedCsvRunsOnlyThatJob) {
  fs::remove(path("out/j2.csv"));
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[j2]: re-running: its CSV out/j2.csv is not there"), std::string::npos)
      << r.err;
  EXPECT_EQ(reportStatuses(), std::vector<std::string>({"done", "done", "ok", "done"}));
  EXPECT_TRUE(fs::exists(path("out/j2.csv")));
}

TEST_F(BatchSkipDone, ChangedInputRunsItsJobs) {
  test::writeTinyLog(path("a.csv"), 3.0);
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rewritten(), std::vector<int>({0, 1, 2}));
  EXPECT_NE(r.err.find("[j0]: re-running: its input a.csv changed since"), std::string::npos)
      << r.err;
}

TEST_F(BatchSkipDone, TornPairRunsAgain) {
  // A CSV newer than its sidecar (another run cut between the renames), and a CSV whose sidecar
  // went first (the old sidecar is removed before the CSV is renamed).
  std::ofstream(path("out/j0.csv"), std::ios::app) << "0,0\n";
  fs::remove(path("out/j3.json"));
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[j0]: re-running: the CSV does not match its sidecar's sha256"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("[j3]: re-running: no sidecar"), std::string::npos) << r.err;
  EXPECT_EQ(reportStatuses(), std::vector<std::string>({"ok", "done", "done", "ok"}));
}

TEST_F(BatchSkipDone, ChangedUrdfRunsItsJob) {
  // A URDF job: its model's sha256 is the file's, read (no model built) for a done job.
  fs::copy_file(test::modelsDir() + "/scara.urdf", path("scara.urdf"));
  writeText(path("u.ini"), "[u]\nurdf = scara.urdf\ninput = a.csv\noutput = out/u.csv\n");
  ASSERT_EQ(runBatchTool(dir_, {"--manifest", "u.ini"}).exit_code, 0);
  const std::vector<app::BatchJob> jobs = app::readManifest(path("u.ini"));
  const std::string cwd = fs::current_path();
  fs::current_path(dir_);
  app::FileHashes hashes;
  EXPECT_TRUE(app::checkJobDone(jobs[0], hashes).done) << app::checkJobDone(jobs[0], hashes).why;
  std::ofstream("scara.urdf", std::ios::app) << "<!-- edited -->\n";
  app::FileHashes fresh;
  const app::DoneCheck c = app::checkJobDone(jobs[0], fresh);
  fs::current_path(cwd);
  EXPECT_FALSE(c.done);
  EXPECT_NE(c.why.find("its model scara.urdf changed since"), std::string::npos) << c.why;
}

TEST_F(BatchSkipDone, EditedSidecarFieldRunsAgainNamingTheKey) {
  // What the sidecar records beyond the settings (a changed default, a numerics change), and the
  // engine of its summary; each edit re-runs j0 only, which writes its sidecar anew.
  const std::vector<std::pair<std::function<void(Json&)>, std::string>> edits = {
      {[](Json& j) { j["dt_s"] = 0.125; }, "its sidecar records dt_s = 0.125, this job 0.001"},
      {[](Json& j) { j["parameters"]["d_joint"] = 123.5; },
       "its sidecar records parameters.d_joint = 123.5, this job "},
      {[](Json& j) { j["interpolation"] = "cubic"; },
       "its sidecar records interpolation = cubic, this job "},
      {[](Json& j) { j["q0"] = "home"; }, "its sidecar's q0 is not a list of numbers"},
      {[](Json& j) { j["summary"]["engine"] = "reference"; },
       "its sidecar records engine = reference, this job simbody"},
      {[](Json& j) { j.erase("input_kind"); }, "its sidecar records no input_kind, this job"},
  };
  for (const auto& [edit, why] : edits) {
    Json sidecar = readJson(path("out/j0.json"));
    edit(sidecar);
    writeText(path("out/j0.json"), sidecar.dump(2));
    const test::ToolRun r = skipDone();
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("note: jobs.ini:1 [j0]: re-running: " + why), std::string::npos) << r.err;
    EXPECT_EQ(reportStatuses(), std::vector<std::string>({"ok", "done", "done", "done"})) << why;
  }
}

TEST_F(BatchSkipDone, MovedOrRenamedJobIsStillDone) {
  // defined_at and the job's name are where it is written, not what it computes.
  writeText(path("jobs.ini"), "# a comment line moves every job\n\n" +
                                  test::tinyManifest(4, {"a.csv", "a.csv", "a.csv", "b.csv"}));
  std::string text = test::readFile(path("jobs.ini"));
  text.replace(text.find("[j2]"), 4, "[renamed]");
  writeText(path("jobs.ini"), text);
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(rewritten(), std::vector<int>{});
  EXPECT_EQ(reportStatuses(), std::vector<std::string>(4, "done"));
}

TEST_F(BatchSkipDone, TruncatedOrDeletedWaypointsRunAgain) {
  writeText(path("jobs.ini"), test::tinyManifest(4, {"a.csv", "a.csv", "a.csv", "b.csv"}) +
                                  "waypoint-tolerance = 0.001\n");  // j3's
  ASSERT_EQ(runBatchTool(dir_, {"--manifest", "jobs.ini"}).exit_code, 0);
  const Json sidecar = readJson(path("out/j3.json"));
  ASSERT_TRUE(sidecar.contains("waypoints_sha256")) << sidecar.dump(2);
  EXPECT_EQ(sidecar["waypoints_sha256"], sha256HexOfFile(path("out/j3.waypoints.csv")));
  EXPECT_FALSE(readJson(path("out/j2.json")).contains("waypoints_sha256"));
  ASSERT_EQ(skipDone().err, "");

  fs::resize_file(path("out/j3.waypoints.csv"), fs::file_size(path("out/j3.waypoints.csv")) / 2);
  const test::ToolRun truncated = skipDone();
  EXPECT_NE(truncated.err.find("[j3]: re-running: its waypoints out/j3.waypoints.csv do not match "
                               "its sidecar's waypoints_sha256"),
            std::string::npos)
      << truncated.err;
  EXPECT_EQ(reportStatuses(), std::vector<std::string>({"done", "done", "done", "ok"}));

  fs::remove(path("out/j3.waypoints.csv"));
  const test::ToolRun deleted = skipDone();
  EXPECT_NE(deleted.err.find("[j3]: re-running: its output out/j3.waypoints.csv listed in its "
                             "sidecar is not there"),
            std::string::npos)
      << deleted.err;
  EXPECT_EQ(reportStatuses(), std::vector<std::string>({"done", "done", "done", "ok"}));
  EXPECT_TRUE(fs::exists(path("out/j3.waypoints.csv")));
}

TEST_F(BatchSkipDone, SidecarOverItsBoundNeitherVouchesNorIsDone) {
  // One bound for every reader of a sidecar: a huge one is refused, not parsed.
  ASSERT_TRUE(app::sidecarVouchesFor(path("out/j0.json"), path("out/j0.csv")));
  std::ofstream(path("out/j0.json"), std::ios::app) << std::string(app::kMaxSidecarBytes, ' ');
  EXPECT_FALSE(app::sidecarVouchesFor(path("out/j0.json"), path("out/j0.csv")));
  const test::ToolRun r = skipDone();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[j0]: re-running: its sidecar cannot be read: out/j0.json: larger than " +
                       std::to_string(app::kMaxSidecarBytes) + " bytes"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(reportStatuses(), std::vector<std::string>({"ok", "done", "done", "done"}));
}

}  // namespace
}  // namespace haptictwin
