// haptictwin-batch --report and --list (docs/batch.md, "Reports, merging and resuming"): the
// report of a run and of a shard holds every job of it as its result was, is staged before any
// job runs (an unwritable path fails first) and never half-written; --list creates nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "batch_manifest.hpp"
#include "batch_report.hpp"
#include "haptictwin/util/sha256.hpp"
#include "json_file.hpp"

#include "batch_tool_run.hpp"  // after the others: merges with other branches

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using test::readJson;
using test::runBatchTool;
using test::tempDir;
using test::writeText;

class BatchReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tempDir("batch-report");
    test::writeTinyLog(dir_ + "/log.csv");
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::string dir_;
};

TEST_F(BatchReport, ReportOfARunHoldsEveryJobAsItsResultWas) {
  // j2 fails: its input does not exist.
  writeText(path("jobs.ini"),
            test::tinyManifest(2) + "[j2]\ninput = missing.csv\noutput = out/j2.csv\n");
  const test::ToolRun run =
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--report", "rep/a.json"});
  ASSERT_EQ(run.exit_code, 1) << run.err;
  const Json r = readJson(path("rep/a.json"));
  EXPECT_EQ(r["format"], "haptictwin-batch-report");
  EXPECT_EQ(r["version"], 1);
  EXPECT_EQ(r["manifest"], "jobs.ini");
  EXPECT_EQ(r["manifest_sha256"], sha256HexOfFile(path("jobs.ini")));
  const std::vector<app::BatchJob> jobs = app::readManifest(path("jobs.ini"));
  EXPECT_EQ(r["jobs_sha256"], app::jobsDigest(jobs));
  EXPECT_EQ(r["jobs"], 3);
  EXPECT_EQ(r["shard"], Json({{"index", 0}, {"count", 1}}));
  EXPECT_EQ(r["skip_done"], false);
  ASSERT_EQ(r["results"].size(), 3u);
  for (int i = 0; i < 2; ++i) {
    const Json& x = r["results"][static_cast<std::size_t>(i)];
    const std::string n = std::to_string(i);
    EXPECT_EQ(x["index"], i);
    EXPECT_EQ(x["name"], "j" + n);
    EXPECT_EQ(x["defined_at"], "jobs.ini:" + std::to_string(1 + 5 * i) + " [j" + n + "]");
    EXPECT_EQ(x["status"], "ok");
    EXPECT_FALSE(x.contains("error"));
    const Json sidecar = readJson(path("out/j" + n + ".json"));
    EXPECT_EQ(x["steps"], sidecar["summary"]["steps"]);
    EXPECT_EQ(x["simulated_s"], sidecar["summary"]["simulated_time_s"]);
    EXPECT_EQ(x["refused_steps"], 0);
    EXPECT_EQ(x["limits_hit"], "-");
    EXPECT_EQ(x["outputs"], Json({"out/j" + n + ".csv", "out/j" + n + ".json"}));
    EXPECT_EQ(x["output_sha256"], sha256HexOfFile(path("out/j" + n + ".csv")));
    EXPECT_EQ(x["output_sha256"], sidecar["output_sha256"]);
  }
  const Json& failed = r["results"][2];
  EXPECT_EQ(failed["status"], "failed");
  EXPECT_NE(failed["error"].get<std::string>().find("missing.csv: no such file"), std::string::npos)
      << failed;
  EXPECT_EQ(failed["outputs"], Json::array());
  // What the run wrote is what the merge reads back.
  EXPECT_EQ(app::readShardReport(path("rep/a.json")).results.size(), 3u);
}

TEST_F(BatchReport, ReportResultIsTheJobResult) {
  app::BatchJob job;
  job.name = "a";
  job.where = "jobs.ini:3 [a]";
  app::JobResult r;
  r.ok = true;
  r.steps = 12;
  r.simulated_s = 0.012;
  r.wall_s = 0.5;
  r.limits_hit = "j1 upper; 2 refused inputs (zero wrench)";
  r.refused_steps = 2;
  r.outputs = {"a.csv", "a.json"};
  r.output_sha256 = "ab";
  const Json x = app::toJson(app::reportResult(7, job, r));
  const Json expected = {{"index", 7},
                         {"name", "a"},
                         {"defined_at", "jobs.ini:3 [a]"},
                         {"status", "ok"},
                         {"steps", 12},
                         {"simulated_s", 0.012},
                         {"wall_s", 0.5},
                         {"limits_hit", "j1 upper; 2 refused inputs (zero wrench)"},
                         {"refused_steps", 2},
                         {"outputs", {"a.csv", "a.json"}},
                         {"output_sha256", "ab"}};
  EXPECT_EQ(x, expected);
  r.done = true;
  EXPECT_EQ(app::toJson(app::reportResult(7, job, r))["status"], "done");
  r.ok = r.done = false;
  r.error = "log.csv:3: bad";
  const Json f = app::toJson(app::reportResult(7, job, r));
  EXPECT_EQ(f["status"], "failed");
  EXPECT_EQ(f["error"], "log.csv:3: bad");
}

TEST_F(BatchReport, ShardReportHoldsOnlyItsShardsJobs) {
  writeText(path("jobs.ini"), test::tinyManifest(7));
  const test::ToolRun run =
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--shard", "1/3", "--report", "s1.json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json r = readJson(path("s1.json"));
  EXPECT_EQ(r["jobs"], 7);
  EXPECT_EQ(r["shard"], Json({{"index", 1}, {"count", 3}}));
  ASSERT_EQ(r["results"].size(), 2u);
  EXPECT_EQ(r["results"][0]["index"], 1);
  EXPECT_EQ(r["results"][1]["index"], 4);
  EXPECT_FALSE(fs::exists(path("out/j0.csv")));  // shard 0's
}

TEST_F(BatchReport, UnusableReportPathFailsBeforeAnyJobRuns) {
  writeText(path("jobs.ini"), test::tinyManifest(2));
  writeText(path("notes.txt"), "x");
  fs::create_directories(path("adir"));
  const std::string manifest = test::readFile(path("jobs.ini"));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"notes.txt/r.json", "cannot create its directory notes.txt"},
      {"adir", "refusing to write the output over a directory"},
      {"jobs.ini", "is the manifest of this run"},
      {"log.csv", "is the input of jobs.ini:1 [j0]"},
      {"out/j1.json", "is the sidecar of jobs.ini:"},
      {"out/j0.csv", "is the trajectory of jobs.ini:1 [j0]"}};
  for (const auto& [report, needle] : cases) {
    const test::ToolRun run = runBatchTool(dir_, {"--manifest", "jobs.ini", "--report", report});
    EXPECT_EQ(run.exit_code, 2) << report;
    EXPECT_NE(run.err.find("--report"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(needle), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("out/j0.csv"))) << "a job ran for --report " << report;
  }
  EXPECT_EQ(test::readFile(path("jobs.ini")), manifest);
}

TEST_F(BatchReport, ReportIsNeverHalfWritten) {
  writeText(path("jobs.ini"), "[a]\nspeed = 3\n");  // refused: no report is written
  writeText(path("r.json"), "old");
  const test::ToolRun refused =
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--report", "r.json"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(test::readFile(path("r.json")), "old");
  writeText(path("jobs.ini"), test::tinyManifest(2));
  const test::ToolRun run = runBatchTool(dir_, {"--manifest", "jobs.ini", "--report", "r.json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(readJson(path("r.json"))["results"].size(), 2u);
  for (const auto& e : fs::directory_iterator(dir_)) {  // its staging file is gone
    EXPECT_EQ(e.path().filename().string().find(".haptictwin-partial-"), std::string::npos)
        << e.path();
  }
}

TEST(BatchJsonFile, NestingDeeperThanTheBoundIsRefusedNamingTheLineAndByte) {
  const std::string dir = tempDir("batch-json-depth");
  const std::size_t n = app::kMaxJsonDepth;
  // At the bound, with brackets inside a string that are not nesting: read.
  writeText(dir + "/ok.json", "{\"s\": \"[[[{{\\\"\",\n\"a\": " + std::string(n - 1, '[') +
                                  std::string(n - 1, ']') + "}");
  EXPECT_NO_THROW(app::readJsonFile(dir + "/ok.json", 1000, "a batch report"));
  // One deeper: refused before the parser builds it, at the opening bracket.
  writeText(dir + "/deep.json", "{\"a\":\n" + std::string(n, '[') + std::string(n, ']') + "}");
  try {
    app::readJsonFile(dir + "/deep.json", 1000, "a batch report");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("deep.json:2: byte " + std::to_string(6 + n) +
                                         ": nested deeper than " + std::to_string(n) +
                                         " levels, the most read as a batch report"),
              std::string::npos)
        << e.what();
  }
}

TEST(BatchJsonFile, AnObjectOfTooManyMembersIsRefusedNamingTheByte) {
  const std::string dir = tempDir("batch-json-members");
  auto object = [](std::size_t n) {  // {"k0":[1,2],"k1":[1,2],...}: array commas do not count
    std::string text = "{";
    for (std::size_t i = 0; i < n; ++i)
      text += (i ? "," : "") + ("\"k" + std::to_string(i)) + "\":[1,2]";
    return text + "}";
  };
  writeText(dir + "/ok.json", object(app::kMaxJsonObjectMembers));
  EXPECT_EQ(app::readJsonFile(dir + "/ok.json", 1 << 20, "a sidecar").size(),
            app::kMaxJsonObjectMembers);
  writeText(dir + "/big.json", object(app::kMaxJsonObjectMembers + 1));
  try {
    app::readJsonFile(dir + "/big.json", 1 << 20, "a sidecar");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("big.json:1: byte "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(": an object of more than 256 members, the most read as "
                                         "a sidecar"),
              std::string::npos)
        << e.what();
  }
}

TEST(BatchJobsDigest, ChangesWithEveryPartOfTheExpansion) {
  auto job = [](const std::string& name, const std::string& output,
                std::map<std::string, std::string> settings) {
    app::BatchJob j;
    j.name = name;
    j.output = output;
    j.settings = std::move(settings);
    return j;
  };
  const std::vector<app::BatchJob> base = {job("a", "o/a.csv", {{"scale", "1"}, {"speed", "2"}}),
                                           job("b", "o/b.csv", {{"scale", "1"}})};
  const std::string d = app::jobsDigest(base);
  EXPECT_EQ(d.size(), 64u);
  EXPECT_EQ(app::jobsDigest(base), d);
  auto changed = [&](auto edit) {
    std::vector<app::BatchJob> jobs = base;
    edit(jobs);
    return app::jobsDigest(jobs);
  };
  EXPECT_NE(changed([](auto& j) { j[1].name = "c"; }), d);
  EXPECT_NE(changed([](auto& j) { j[0].output = "o/x.csv"; }), d);
  EXPECT_NE(changed([](auto& j) { j[0].settings["speed"] = "3"; }), d);
  EXPECT_NE(changed([](auto& j) { j[1].settings["speed"] = "2"; }), d);
  EXPECT_NE(changed([](auto& j) { std::swap(j[0], j[1]); }), d);
  EXPECT_NE(changed([](auto& j) { j.pop_back(); }), d);
  // Fields are length-prefixed: moving a byte from one field to the next changes the digest.
  EXPECT_NE(app::jobsDigest({job("ab", "c", {})}), app::jobsDigest({job("a", "bc", {})}));
  EXPECT_NE(app::jobsDigest({job("n", "o", {{"ab", "c"}})}),
            app::jobsDigest({job("n", "o", {{"a", "bc"}})}));
}

TEST_F(BatchReport, StagingFileOfAKilledRunIsRemovedWithANote) {
  writeText(path("jobs.ini"), test::tinyManifest(1));
  const pid_t child = ::fork();  // reaped at once: no process has this id
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = ".r.json.haptictwin-partial-" + std::to_string(child) + "-0";
  writeText(path(dead), "{\"format\": ");
  const test::ToolRun run = runBatchTool(dir_, {"--manifest", "jobs.ini", "--report", "r.json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(fs::exists(path(dead)));
  EXPECT_NE(run.err.find("note: --report: removed " + dead +
                         ", left by a process that is no longer running"),
            std::string::npos)
      << run.err;
}

TEST_F(BatchReport, RunFromFlagsReportsItsOneJob) {
  const test::ToolRun run = runBatchTool(
      dir_, {"--input", "log.csv", "--output", "one.csv", "--report", "one-report.json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Json r = readJson(path("one-report.json"));
  EXPECT_EQ(r["manifest"], "");
  EXPECT_EQ(r["jobs"], 1);
  EXPECT_EQ(r["results"][0]["status"], "ok");
}

// A job key beside --manifest would apply to no job: refused before anything runs, naming it.
TEST_F(BatchReport, AJobFlagBesideAManifestIsRefusedNotIgnored) {
  writeText(path("jobs.ini"), "[a]\ninput = log.csv\noutput = out/a.csv\n");
  for (const std::vector<std::string>& flag : {std::vector<std::string>{"--output-every", "10"},
                                               {"--d-cart-p", "5"},
                                               {"--model", "scara"}}) {
    const test::ToolRun run = runBatchTool(dir_, {"--manifest", "jobs.ini", flag[0], flag[1]});
    EXPECT_EQ(run.exit_code, 2) << flag[0];
    EXPECT_NE(run.err.find(flag[0] + " does nothing with --manifest"), std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(path("out/a.csv"))) << flag[0] << ": a job ran";
  }
}

TEST_F(BatchReport, ListPrintsTheShardsJobsAndCreatesNothing) {
  writeText(path("jobs.ini"),
            "[a]\ninput = log.csv\noutput = out/sub/a.csv\n\n[b\x1b]\ninput = log.csv\n"
            "output = out/b.csv\n\n[c]\ninput = log.csv\noutput = out/c.csv\n");
  const test::ToolRun all = runBatchTool(dir_, {"--manifest", "jobs.ini", "--list"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(all.out,
            "index\tname\toutput\tdefined_at\n"
            "0\ta\tout/sub/a.csv\tjobs.ini:1 [a]\n"
            "1\t'b\\x1b'\tout/b.csv\tjobs.ini:5 ['b\\x1b']\n"
            "2\tc\tout/c.csv\tjobs.ini:9 [c]\n");
  const test::ToolRun shard =
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--list", "--shard", "1/2"});
  EXPECT_EQ(shard.out,
            "index\tname\toutput\tdefined_at\n1\t'b\\x1b'\tout/b.csv\tjobs.ini:5 "
            "['b\\x1b']\n");
  EXPECT_FALSE(fs::exists(path("out"))) << "--list created the outputs' directory";
  // Checked as a run checks: colliding outputs and a bad manifest exit 2.
  writeText(path("jobs.ini"),
            "[a]\ninput = log.csv\noutput = x.csv\n\n[b]\ninput = log.csv\n"
            "output = x.csv\n");
  const test::ToolRun collide = runBatchTool(dir_, {"--manifest", "jobs.ini", "--list"});
  EXPECT_EQ(collide.exit_code, 2);
  EXPECT_NE(collide.err.find("are the same file"), std::string::npos) << collide.err;
  EXPECT_EQ(
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--list", "--report", "r.json"}).exit_code, 2);
}

}  // namespace
}  // namespace haptictwin
