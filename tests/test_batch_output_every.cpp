// --output-every N (docs/batch.md): the trajectory CSV keeps rows 0, N, 2N, ... and the last, each
// exactly as the full run wrote it; N = 1 is the full run byte for byte; the statistics and the
// waypoints still see every step; a bad N is refused naming the key and where it was given.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "job_recording.hpp"
#include "test_support.hpp"

#include "batch_test_files.hpp"  // after the others: merges with other branches

namespace haptictwin {
namespace {

using app::BatchJob;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A 1.5 s tour on the Panda (1500 steps, rows 0 to 1500), with waypoints; `every` empty: the
// key not given.
BatchJob tourJob(const std::string& dir, const std::string& name, const std::string& every) {
  static const std::string input = [] {
    const std::string d = test::tempDir("output-every-input");
    writeWrenchLogCsv(d + "/log.csv", test::tourLog(1.5));
    return d + "/log.csv";
  }();
  BatchJob job = test::wrenchJob(dir, name, input);
  app::setJobOption(job, "waypoint-tolerance", "0.001", "test");
  if (!every.empty()) app::setJobOption(job, "output-every", every, "test");
  const app::JobResult r = app::runBatchJob(job, nullptr);
  EXPECT_TRUE(r.ok) << r.error;
  return job;
}

Json summaryWithoutWallTime(const std::string& sidecar) {
  Json summary = Json::parse(test::readFile(sidecar)).at("summary");
  summary.erase("wall_time_s");
  summary.erase("steps_per_s");
  return summary;
}

TEST(BatchOutputEvery, OneIsTheFullOutputByteForByte) {
  const std::string dir = test::tempDir("output-every-1");
  const BatchJob full = tourJob(dir, "full", "");
  const BatchJob one = tourJob(dir, "one", "1");
  EXPECT_EQ(test::readFile(one.output), test::readFile(full.output));
  EXPECT_EQ(test::readFile(dir + "/one.waypoints.csv"),
            test::readFile(dir + "/full.waypoints.csv"));
  // The sidecar records the N given, as every key a job sets.
  EXPECT_EQ(Json::parse(test::readFile(dir + "/one.json")).at("settings").at("output-every"), "1");
}

TEST(BatchOutputEvery, KeepsEveryNthRowAndTheLastAsTheFullRunWroteThem) {
  const std::string dir = test::tempDir("output-every-n");
  const BatchJob full = tourJob(dir, "full", "");
  const std::vector<std::string> all = lines(test::readFile(full.output));
  ASSERT_EQ(all.size(), 1502u);  // the header, rows 0 to 1500
  for (const std::size_t n :
       {std::size_t{7}, std::size_t{5}, std::size_t{1500}, std::size_t{4000}}) {
    const std::string name = "every" + std::to_string(n);
    const BatchJob kept = tourJob(dir, name, std::to_string(n));
    std::vector<std::string> expected = {all[0]};
    for (std::size_t row = 0; row <= 1500; ++row) {
      if (row % n == 0 || row == 1500) expected.push_back(all[row + 1]);
    }
    EXPECT_EQ(lines(test::readFile(kept.output)), expected) << n;
    // The simulation, its statistics and the waypoints still see every step.
    EXPECT_EQ(summaryWithoutWallTime(dir + "/" + name + ".json"),
              summaryWithoutWallTime(dir + "/full.json"))
        << n;
    EXPECT_EQ(test::readFile(dir + "/" + name + ".waypoints.csv"),
              test::readFile(dir + "/full.waypoints.csv"))
        << n;
  }
}

void expectRefused(const std::string& value, const std::string& where,
                   const std::vector<std::string>& needles) {
  BatchJob job;
  try {
    app::setJobOption(job, "output-every", value, where);
    ADD_FAILURE() << value << " accepted";
  } catch (const std::invalid_argument& e) {
    for (const std::string& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

TEST(BatchOutputEvery, ABadNIsRefusedNamingTheKey) {
  expectRefused("0", "--output-every",
                {"--output-every", "outside the accepted range [1, 1000000]"});
  expectRefused("1000001", "--output-every", {"--output-every", "[1, 1000000]"});
  expectRefused("99999999999999999999999", "--output-every", {"outside the accepted range"});
  for (const char* bad : {"-1", "1.5", "1e3", "2x", ""}) {
    expectRefused(bad, "--output-every", {"--output-every", "is not a whole number"});
  }
  BatchJob job;  // the bound itself is accepted
  app::setJobOption(job, "output-every", "1000000", "test");
  EXPECT_EQ(job.output_every, app::kMaxOutputEvery);

  const std::string dir = test::tempDir("output-every-manifest");
  test::writeText(dir + "/jobs.ini", "[j]\ninput = a.csv\noutput = b.csv\noutput-every = 0\n");
  try {
    app::readManifest(dir + "/jobs.ini");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("jobs.ini:4 [j]: output-every = 0"), std::string::npos)
        << e.what();
  }
}

// The last kept row is the final state only if the job records exactly the rows it announced:
// finish() refuses otherwise, and every = 0 is refused at construction.
TEST(JobRecording, FinishRefusesFewerOrMoreRowsThanAnnouncedAndEveryZeroIsRefused) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  const Twin twin(model, TwinParameters{}, TwinPlacement{});
  for (const int recorded : {4, 5, 6}) {
    std::ostringstream csv;
    app::JobRecording recording(twin, 5, false, csv, false, 2);
    for (int k = 0; k < recorded; ++k) recording.record(Vector6d::Zero());
    if (recorded == 5) {
      EXPECT_NO_THROW(recording.finish());
      EXPECT_EQ(lines(csv.str()).size(), 1u + 3u) << "header and rows 0, 2, 4";
    } else {
      EXPECT_THROW(recording.finish(), std::logic_error) << recorded << " rows of 5";
    }
  }
  std::ostringstream csv;
  EXPECT_THROW(app::JobRecording(twin, 5, false, csv, false, 0), std::invalid_argument);
}

}  // namespace
}  // namespace haptictwin
