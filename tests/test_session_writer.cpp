// The node's recording: the writer thread turns records into the batch tool's trajectory CSV
// (plus the node's columns) and a replayable wrench log, published only by finish().
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/session_writer.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("haptictwin_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

TEST(SessionWriter, WritesTheBatchColumnsThenOursAndAReplayableWrenchLog) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{});
  const std::string dir = tempDir("writer");
  const std::string csv = dir + "/s.csv", log = dir + "/s.wrench.csv";
  SessionWriter writer(twin, csv, log, 1e-3, 64);
  EXPECT_TRUE(fs::exists(csv + ".partial"));
  EXPECT_FALSE(fs::exists(csv));
  writer.start();
  // More records than the ring holds at once: the writer drains while we push.
  for (std::uint64_t k = 1; k <= 5000; ++k) {
    NodeRecord r;
    r.twin_step = k;
    r.twin_time_s = static_cast<double>(k) * 1e-3;
    r.wrench_F_H = {0.1 * static_cast<double>(k), 0, 0, 0, 0, -1.0 / 3.0};
    while (!writer.getRing().push(r)) std::this_thread::yield();
  }
  EXPECT_EQ(writer.finish(), 5000u);
  EXPECT_FALSE(fs::exists(csv + ".partial"));
  const std::vector<std::string> lines = readLines(csv);
  ASSERT_EQ(lines.size(), 1u + 1u + 5000u);  // header, initial row, one per step
  const TrajectoryRecorder layout(*model, 0, true);
  std::string header;
  for (const std::string& c : layout.getColumnNames()) header += (header.empty() ? "" : ",") + c;
  for (const std::string& c : SessionWriter::nodeColumns()) header += "," + c;
  EXPECT_EQ(lines[0], header);
  // The wrench log reads back with the batch tool's strict reader, bit-exact, at k * dt.
  const std::vector<TimedRow> rows = readTimedCsv(log, wrenchLogColumns());
  ASSERT_EQ(rows.size(), 5000u);
  EXPECT_EQ(rows[0].time_s, 0.0);
  EXPECT_EQ(rows[4999].time_s, 4999 * 1e-3);
  EXPECT_EQ(rows[4999].values[0], 0.1 * 5000.0);
  EXPECT_EQ(rows[4999].values[5], -1.0 / 3.0);
}

TEST(SessionWriter, AbandonLeavesNothingBehind) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{});
  const std::string dir = tempDir("abandon");
  {
    SessionWriter writer(twin, dir + "/a.csv", dir + "/a.wrench.csv", 1e-3, 64);
    writer.start();
    writer.abandon();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  {
    SessionWriter writer(twin, dir + "/b.csv", dir + "/b.wrench.csv", 1e-3, 64);
  }  // destroyed without finish(): abandoned
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(SessionWriter, UnwritableDirectoryIsNamed) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{});
  try {
    SessionWriter writer(twin, "/nonexistent-dir/x.csv", "/nonexistent-dir/x.wrench.csv", 1e-3, 64);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv.partial"), std::string::npos);
  }
}

}  // namespace
}  // namespace haptictwin
