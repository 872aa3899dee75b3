// The trajectory CSV: header, one row per step, exact round trip of every value, atomic writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

TEST(TrajectoryCsv, HeaderRowsAndExactRoundTrip) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("scara"), *model));
  TrajectoryRecorder rec(*model, 300);
  ScriptedWrench script;
  for (int k = 0; k < 250; ++k) {
    const Vector6d w = script.calcWrench_F_H(k * 1e-3);
    twin.step(1e-3, w);
    rec.record(twin, w);
  }
  const std::string path = test::writeTempFile("traj.csv", "");
  writeTrajectoryCsvFile(path, rec);
  std::istringstream in(test::readFile(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  ASSERT_EQ(static_cast<int>(header.size()), rec.getNumColumns());
  EXPECT_EQ(header.front(), "time_s");
  EXPECT_NE(std::find(header.begin(), header.end(), "q_scara_joint3"), header.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "limit_scara_joint2"), header.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "quat_HF_setpoint_w"), header.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "m_F_H_z"), header.end());
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    ASSERT_EQ(cells.size(), header.size()) << "row " << rows;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      ASSERT_EQ(std::strtod(cells[c].c_str(), nullptr), rec.get(rows, static_cast<int>(c)))
          << header[c] << " row " << rows;
    }
    ++rows;
  }
  EXPECT_EQ(rows, 250u);
  EXPECT_DOUBLE_EQ(rec.get(249, 0), 0.25);
}

TEST(AtomicFile, FailedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string path = test::writeTempFile("atomic.txt", "old content");
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("writer failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(test::readFile(path), "old content");
  const auto dir = std::filesystem::path(path).parent_path();
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
}

TEST(AtomicFile, UnwritableDirectoryNamesThePath) {
  try {
    writeFileAtomically("/nonexistent-dir/out.csv", [](std::ostream& out) { out << "x"; });
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/out.csv"), std::string::npos);
  }
}

}  // namespace
}  // namespace haptictwin
