// haptictwin-batch --merge-reports (docs/batch.md, "Reports, merging and resuming"): 3 shards of a
// 7-job manifest merged into one status per job, checked against the outputs as they are now;
// reports of another manifest, of one shard twice, of other shard counts, non-reports and
// malformed reports are refused (exit 2) naming the file and the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "batch_report.hpp"
#include "json_file.hpp"

#include "batch_tool_run.hpp"  // after the others: merges with other branches

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using test::readJson;
using test::runBatchTool;
using test::writeText;

class BatchMerge : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::tempDir("batch-merge");
    test::writeTinyLog(path("log.csv"));
    writeManifest(test::tinyManifest(7));
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  void writeManifest(const std::string& text) { writeText(path("jobs.ini"), text); }
  // Runs the 3 shards, each with its report in rep/.
  void runShards() {
    for (int s = 0; s < 3; ++s) {
      const std::string i = std::to_string(s);
      const test::ToolRun r = runBatchTool(dir_, {"--manifest", "jobs.ini", "--shard", i + "/3",
                                                  "--report", "rep/shard-" + i + ".json"});
      ASSERT_LE(r.exit_code, 1) << r.err;
    }
  }
  test::ToolRun merge(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args = {"--manifest", "jobs.ini", "--merge-reports", "rep"};
    args.insert(args.end(), extra.begin(), extra.end());
    return runBatchTool(dir_, args);
  }
  // The merged report's status of every job.
  std::vector<std::string> statuses() {
    const test::ToolRun r = merge({"--report", "merged.json"});
    EXPECT_LE(r.exit_code, 1) << r.err;
    std::vector<std::string> out;
    const Json merged = readJson(path("merged.json"));
    for (const Json& x : merged["results"]) out.push_back(x["status"]);
    return out;
  }
  // The table line of job `name`.
  static std::string lineOf(const std::string& table, const std::string& name) {
    const std::size_t at = table.find("\n" + name + " ");
    return at == std::string::npos ? "" : table.substr(at + 1, table.find('\n', at + 1) - at - 1);
  }
  std::string dir_;
};

TEST_F(BatchMerge, CompleteMergeExitsZeroAndListsEveryJob) {
  runShards();
  const test::ToolRun r = merge({"--report", "merged/all.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int i = 0; i < 7; ++i) {
    const std::string line = lineOf(r.out, "j" + std::to_string(i));
    EXPECT_NE(line.find(" ok "), std::string::npos) << r.out;
    EXPECT_NE(line.find(" 10 "), std::string::npos) << line;  // its steps
  }
  EXPECT_NE(r.out.find("7 of 7 jobs ok; 3 of 3 shards reported\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
  const Json m = readJson(path("merged/all.json"));
  EXPECT_EQ(m["format"], "haptictwin-batch-merged-report");
  EXPECT_EQ(m["complete"], true);
  EXPECT_EQ(m["jobs"], 7);
  const Json shards = Json::parse(R"({"count": 3, "reported": [0, 1, 2], "missing": []})");
  EXPECT_EQ(m["shards"], shards);
  const Json counts = {{"ok", 7}, {"failed", 0}, {"unreported", 0}, {"absent", 0}, {"mismatch", 0}};
  EXPECT_EQ(m["counts"], counts);
  ASSERT_EQ(m["results"].size(), 7u);
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m["results"][j]["index"], j);
}

TEST_F(BatchMerge, MissingReportLeavesExactlyItsShardsJobsUnreported) {
  runShards();
  fs::remove(path("rep/shard-1.json"));
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("5 of 7 jobs ok; 2 of 3 shards reported (missing: 1)\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("shard 1/3 has no report"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--shard 1/3 --skip-done"), std::string::npos) << r.err;
  EXPECT_EQ(statuses(),
            std::vector<std::string>({"ok", "unreported", "ok", "ok", "unreported", "ok", "ok"}));
  const Json unreported = readJson(path("merged.json"))["results"][4];
  EXPECT_EQ(unreported["name"], "j4");
  EXPECT_EQ(unreported["defined_at"], "jobs.ini:21 [j4]");
  EXPECT_EQ(unreported["reason"], "shard 1/3 has no report");
  EXPECT_EQ(readJson(path("merged.json"))["shards"]["missing"], Json::array({1}));
}

TEST_F(BatchMerge, FailedJobIsFailedWithItsReason) {
  writeManifest(test::tinyManifest(5) + "[j5]\ninput = nope.csv\noutput = out/j5.csv\n\n" +
                "[j6]\ninput = log.csv\noutput = out/j6.csv\n");
  runShards();
  const test::ToolRun r = merge({"--report", "merged.json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(lineOf(r.out, "j5").find("FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("failed: jobs.ini:26 [j5]: nope.csv: no such file"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--shard 2/3 --skip-done"), std::string::npos) << r.err;
  const Json m = readJson(path("merged.json"));
  EXPECT_EQ(m["results"][5]["status"], "failed");
  EXPECT_NE(m["results"][5]["reason"].get<std::string>().find("nope.csv"), std::string::npos);
  EXPECT_EQ(m["counts"]["failed"], 1);
  EXPECT_EQ(m["complete"], false);
}

TEST_F(BatchMerge, DeletedCsvIsAbsentAndAChangedOneIsAMismatch) {
  runShards();
  fs::remove(path("out/j3.csv"));
  std::ofstream(path("out/j4.csv"), std::ios::app) << "1";
  fs::remove(path("out/j6.json"));
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("absent: jobs.ini:16 [j3]: its trajectory out/j3.csv is not there"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("mismatch: jobs.ini:21 [j4]: the CSV does not match its sidecar's sha256"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("absent: jobs.ini:31 [j6]: its sidecar out/j6.json is not there"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(statuses(),
            std::vector<std::string>({"ok", "ok", "ok", "absent", "mismatch", "ok", "absent"}));
}

TEST_F(BatchMerge, OutputsReplacedByAnotherRunAreAMismatch) {
  runShards();
  // j0 (the SCARA's) overwritten by a flags run on another model: a complete, consistent pair
  // that does not describe j0.
  const test::ToolRun flags =
      runBatchTool(dir_, {"--input", "log.csv", "--output", "out/j0.csv", "--model", "panda"});
  ASSERT_EQ(flags.exit_code, 0) << flags.err;
  // j2's CSV is not the one its shard's report ran (as if its outputs were replaced since).
  Json shard2 = readJson(path("rep/shard-2.json"));
  ASSERT_EQ(shard2["results"][0]["index"], 2);
  shard2["results"][0]["output_sha256"] = std::string(64, '0');
  writeText(path("rep/shard-2.json"), shard2.dump(2));
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("mismatch: jobs.ini:1 [j0]: its sidecar records "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("mismatch: jobs.ini:11 [j2]: its CSV out/j2.csv is not the one this report "
                       "ran"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("5 of 7 jobs ok; 3 of 3 shards reported\n"), std::string::npos) << r.out;
  EXPECT_EQ(statuses(),
            std::vector<std::string>({"mismatch", "ok", "mismatch", "ok", "ok", "ok", "ok"}));
}

TEST_F(BatchMerge, InputEditedAfterTheRunIsAMismatch) {
  runShards();
  test::writeTinyLog(path("log.csv"), 2.0);
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("mismatch: jobs.ini:6 [j1]: its input log.csv changed since"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(statuses(), std::vector<std::string>(7, "mismatch"));
}

TEST_F(BatchMerge, TruncatedWaypointsAreAMismatchAndDeletedOnesAbsent) {
  writeManifest(test::tinyManifest(7) + "waypoint-tolerance = 0.001\n");  // j6's
  runShards();
  ASSERT_EQ(merge().exit_code, 0);
  fs::resize_file(path("out/j6.waypoints.csv"), fs::file_size(path("out/j6.waypoints.csv")) / 2);
  const test::ToolRun truncated = merge();
  EXPECT_EQ(truncated.exit_code, 1);
  EXPECT_NE(truncated.err.find("mismatch: jobs.ini:31 [j6]: its waypoints out/j6.waypoints.csv do "
                               "not match its sidecar's waypoints_sha256"),
            std::string::npos)
      << truncated.err;
  fs::remove(path("out/j6.waypoints.csv"));
  const test::ToolRun deleted = merge();
  EXPECT_EQ(deleted.exit_code, 1);
  EXPECT_NE(deleted.err.find("absent: jobs.ini:31 [j6]: its waypoints out/j6.waypoints.csv is not "
                             "there"),
            std::string::npos)
      << deleted.err;
  EXPECT_EQ(statuses(), std::vector<std::string>({"ok", "ok", "ok", "ok", "ok", "ok", "absent"}));
}

TEST_F(BatchMerge, ReportOfAnotherManifestIsRefusedNamingIt) {
  runShards();
  writeManifest(test::tinyManifest(7) + "d-cart-p = 30\n");  // a value of j6 edited
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rep/shard-0.json: a report of another manifest"), std::string::npos)
      << r.err;
}

TEST_F(BatchMerge, ReportOfAnotherExpansionIsRefusedNamingIt) {
  runShards();
  Json r1 = readJson(path("rep/shard-1.json"));
  r1["jobs_sha256"] = std::string(64, '0');
  writeText(path("rep/shard-1.json"), r1.dump());
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rep/shard-1.json: a report of another expansion of jobs.ini"),
            std::string::npos)
      << r.err;
}

TEST_F(BatchMerge, TwoReportsOfOneShardAreRefusedNamingBoth) {
  runShards();
  fs::copy_file(path("rep/shard-1.json"), path("rep/shard-1-again.json"));
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rep/shard-1-again.json and rep/shard-1.json both report shard 1/3"),
            std::string::npos)
      << r.err;
}

TEST_F(BatchMerge, ReportsOfDifferentShardCountsAreRefusedNamingBoth) {
  runShards();
  ASSERT_EQ(
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--shard", "0/2", "--report", "rep/two-0.json"})
          .exit_code,
      0);
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rep/two-0.json reports shard 0/2 and rep/shard-0.json a shard of 3"),
            std::string::npos)
      << r.err;
}

TEST_F(BatchMerge, NonReportJsonIsRefused) {
  runShards();
  writeText(path("rep/notes.json"), R"({"a": 1})");
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rep/notes.json: not a haptictwin-batch report (no 'format' key): point "
                       "--merge-reports at the directory of --report files"),
            std::string::npos)
      << r.err;
  // The outputs' directory holds the sidecars: not reports either.
  fs::remove(path("rep/notes.json"));
  const test::ToolRun out =
      runBatchTool(dir_, {"--manifest", "jobs.ini", "--merge-reports", "out"});
  EXPECT_EQ(out.exit_code, 2);
  EXPECT_NE(out.err.find("point --merge-reports at the directory of --report files"),
            std::string::npos)
      << out.err;
}

TEST_F(BatchMerge, MalformedReportsAreRefusedNamingTheField) {
  runShards();
  const Json good = readJson(path("rep/shard-1.json"));
  const std::string file = path("rep/shard-1.json");
  struct Case {
    std::function<void(Json&)> edit;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {[](Json& j) { j["results"][0]["steps"] = "ten"; },
       "field 'results[0].steps': expected a "
       "whole number >= 0, found \"ten\""},
      {[](Json& j) { j["results"][1]["steps"] = -1; }, "field 'results[1].steps'"},
      {[](Json& j) { j["results"][0]["index"] = 99; },
       "field 'results[0].index': 99 is more "
       "than 6"},
      {[](Json& j) { j["results"][0]["index"] = 2; },
       "field 'results[0].index': job 2 is not in "
       "shard 1/3"},
      {[](Json& j) { j["results"][1]["index"] = 1; },
       "field 'results[1].index': job 1 is "
       "reported twice"},
      {[](Json& j) { j["results"][0]["status"] = "okay"; },
       "field 'results[0].status': 'okay' "
       "is not one of ok, failed, done"},
      {[](Json& j) { j["results"][0]["status"] = "failed"; }, "field 'results[0].error': missing"},
      {[](Json& j) { j["results"][0]["wall_s"] = nullptr; }, "field 'results[0].wall_s'"},
      {[](Json& j) { j["results"][0]["outputs"] = {1}; }, "field 'results[0].outputs'"},
      {[](Json& j) { j["results"][0].erase("name"); }, "field 'results[0].name': missing"},
      {[](Json& j) { j["results"][0]["name"] = "jx"; },
       "field 'results[0].name': jx is not job "
       "1's name j1"},
      {[](Json& j) { j["results"].erase(1); }, "field 'results': 1 results for the 2 jobs"},
      {[](Json& j) { j["results"] = Json::object(); }, "field 'results': expected an array"},
      {[](Json& j) { j["shard"]["index"] = 3; }, "field 'shard.index': 3 is more than 2"},
      {[](Json& j) { j["shard"]["count"] = 2000000; },
       "field 'shard.count': 2000000 is more "
       "than 1000000"},
      {[](Json& j) { j["version"] = 2; }, "field 'version': 2 is not a version"},
      {[](Json& j) { j["skip_done"] = 1; }, "field 'skip_done': expected true or false"},
      {[](Json& j) { j["jobs"] = 1e9; }, "field 'jobs'"},
  };
  for (const Case& c : cases) {
    Json edited = good;
    c.edit(edited);
    writeText(file, edited.dump());
    const test::ToolRun r = merge();
    EXPECT_EQ(r.exit_code, 2) << c.needle;
    EXPECT_NE(r.err.find("rep/shard-1.json: " + c.needle), std::string::npos)
        << "expected '" << c.needle << "' in: " << r.err;
  }
  // Truncated: half of it.
  const std::string text = good.dump();
  writeText(file, text.substr(0, text.size() / 2));
  const test::ToolRun r = merge();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("rep/shard-1.json: not valid JSON (expected a batch report)"),
            std::string::npos)
      << r.err;
  // No report at all, and not a directory.
  fs::remove_all(path("rep"));
  fs::create_directories(path("rep"));
  EXPECT_NE(merge().err.find("no .json file"), std::string::npos);
  EXPECT_NE(runBatchTool(dir_, {"--manifest", "jobs.ini", "--merge-reports", "log.csv"})
                .err.find("--merge-reports log.csv: not a directory"),
            std::string::npos);
  EXPECT_NE(runBatchTool(dir_, {"--merge-reports", "rep"}).err.find("needs --manifest"),
            std::string::npos);
}

TEST_F(BatchMerge, MergedReportNeverReplacesAReportItReads) {
  runShards();
  const std::string shard0 = test::readFile(path("rep/shard-0.json"));
  // Into a directory merged (over a report or beside them): refused, nothing read or written.
  for (const std::string report : {"rep/shard-0.json", "rep/merged.json", "./rep/../rep/m.json"}) {
    const test::ToolRun over = merge({"--report", report});
    EXPECT_EQ(over.exit_code, 2);
    EXPECT_NE(over.err.find("--report " + report +
                            " is in the directory merged rep: every later "
                            "merge of it would read it; write it elsewhere"),
              std::string::npos)
        << over.err;
  }
  EXPECT_EQ(test::readFile(path("rep/shard-0.json")), shard0);
  EXPECT_FALSE(fs::exists(path("rep/merged.json")));
  // A merged report put there anyway is refused by the next merge, naming it.
  ASSERT_EQ(merge({"--report", "merged.json"}).exit_code, 0);
  fs::copy_file(path("merged.json"), path("rep/merged.json"));
  const test::ToolRun again = merge();
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("rep/merged.json: a merged report, not a shard's"), std::string::npos)
      << again.err;
}

TEST(BatchJsonFile, FileOverItsBoundIsRefusedNamingIt) {
  const std::string dir = test::tempDir("batch-json-file");
  writeText(dir + "/r.json", R"({"format": "haptictwin-batch-report", "pad": "0123456789"})");
  EXPECT_NO_THROW(app::readJsonFile(dir + "/r.json", 100, "a batch report"));
  try {
    app::readJsonFile(dir + "/r.json", 20, "a batch report");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("r.json: larger than 20 bytes, the most read as a batch "
                                         "report"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace haptictwin
