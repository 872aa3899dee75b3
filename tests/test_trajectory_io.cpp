// The trajectory CSV: header, one row per step, exact round trip of every value, atomic writes.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <limits>
#include <sstream>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/gnuplot_plots.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/util/step_count.hpp"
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
    EXPECT_EQ(e.path().string().find(".haptictwin-partial-"), std::string::npos) << e.path();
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

// Before: --duration 4.3e14 gave a capacity whose rows x columns wrapped size_t; the recorder
// allocated the wrapped (small) size and record() wrote past it (SIGSEGV).
TEST(TrajectoryRecorder, ACapacityBeyondTheMemoryBoundIsRefusedNotWrapped) {
  const RobotModel model = loadBuiltinModel("panda");
  const std::size_t columns = TrajectoryRecorder(model, 0).getColumnNames().size();
  const std::size_t wraps = std::numeric_limits<std::size_t>::max() / columns + 2;
  EXPECT_THROW(TrajectoryRecorder(model, wraps), std::invalid_argument);
  const std::size_t fits = kMaxRecordingBytes / (columns * sizeof(double));
  EXPECT_THROW(TrajectoryRecorder(model, fits + 1), std::invalid_argument);
  EXPECT_NO_THROW(checkRecordingSize(fits, columns, "fits"));
  try {
    checkRecordingSize(fits + 1, columns, "--duration 1e9");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("--duration 1e9"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(kMaxRecordingBytes)), std::string::npos) << msg;
  }
}

TEST(StepCount, CountsAndRefusalsNameTheValueAndTheLimit) {
  EXPECT_EQ(countSteps(10.0, 1e-3, "d"), 10000u);
  EXPECT_EQ(countSteps(0.0, 1e-3, "d"), 0u);
  // Through the end: every step up to the one containing the time, k * dt itself included.
  EXPECT_EQ(countSteps(0.999, 1e-3, "d", StepRounding::kThroughEnd), 1000u);
  EXPECT_EQ(countSteps(0.0, 1e-3, "d", StepRounding::kThroughEnd), 1u);
  const double max_s = static_cast<double>(kMaxSteps) * 1e-3;
  EXPECT_EQ(countSteps(max_s, 1e-3, "d"), kMaxSteps);
  auto message = [](double duration, double dt) {
    try {
      countSteps(duration, dt, "--duration");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  for (const double bad : {4.3e14, 1e308, max_s * 1.001, std::numeric_limits<double>::infinity(),
                           std::nan(""), -1.0, -100.0}) {
    const std::string msg = message(bad, 1e-3);
    EXPECT_EQ(msg.rfind("--duration: ", 0), 0u) << bad << ": " << msg;
  }
  EXPECT_NE(message(4.3e14, 1e-3).find("limit of " + std::to_string(kMaxSteps)), std::string::npos);
  EXPECT_NE(message(4.3e14, 1e-3).find("4.3e+14 s"), std::string::npos);
  EXPECT_NE(message(-100.0, 1e-3).find("negative"), std::string::npos);
  EXPECT_NE(message(1.0, 1e-300).find("shortest control period"), std::string::npos);
  EXPECT_THROW(checkControlPeriod(1e-300, 0.05, "--dt"), std::invalid_argument);
  EXPECT_THROW(checkControlPeriod(0.06, 0.05, "--dt"), std::invalid_argument);
  EXPECT_NO_THROW(checkControlPeriod(kMinControlPeriod_s, 0.05, "--dt"));
}

// Before: the rename replaced a symbolic link, a FIFO or a device node at the target.
TEST(AtomicFile, ANonRegularTargetIsRefusedAndKept) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("haptictwin-special-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string target = (dir / "target.txt").string(), link = (dir / "link").string(),
                    fifo = (dir / "fifo").string();
  { std::ofstream(target) << "kept"; }
  std::filesystem::create_symlink(target, link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& [path, what] : std::vector<std::pair<std::string, std::string>>{
           {link, "a symbolic link"}, {fifo, "a FIFO"}, {dir.string(), "a directory"}}) {
    try {
      writeFileAtomically(path, [](std::ostream& out) { out << "new"; });
      ADD_FAILURE() << path << " replaced";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_EQ(test::readFile(target), "kept");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()),
            3);  // no staging file left
}

// Before: the y-range was gnuplot's autoscale, which ended exactly at SCARA joint3's limits
// [0, 0.2] m (the data touch both), so both dashed limit lines lay on the frame.
TEST(JointPlots, EveryLimitLineIsInsideThePanel) {
  const RobotModel scara = loadBuiltinModel("scara");
  const Joint& quill = scara.getJoint(2);
  ASSERT_EQ(quill.lower, 0.0);
  ASSERT_EQ(quill.upper, 0.2);
  const auto [lo, hi] = jointPlotYRange(0.0, 0.2, quill);
  EXPECT_DOUBLE_EQ(lo, -kPlotRangePadding * 0.2);
  EXPECT_DOUBLE_EQ(hi, 0.2 + kPlotRangePadding * 0.2);
  // Data beyond a limit (a twin pressed into a stop) widen the range; the limits stay inside.
  const auto [lo2, hi2] = jointPlotYRange(-0.1, 0.05, quill);
  EXPECT_DOUBLE_EQ(lo2, -0.1 - kPlotRangePadding * 0.3);
  EXPECT_DOUBLE_EQ(hi2, 0.2 + kPlotRangePadding * 0.3);
  // A continuous joint has no limit lines: the data alone, and a constant is padded too.
  Joint wheel = quill;
  wheel.type = JointType::kContinuous;
  const auto [lo3, hi3] = jointPlotYRange(2.0, 2.0, wheel);
  EXPECT_DOUBLE_EQ(lo3, 2.0 - kPlotRangePadding * 2.0);
  EXPECT_DOUBLE_EQ(hi3, 2.0 + kPlotRangePadding * 2.0);
}

// The script drawn from a CSV sets each panel's range from that panel's data and limits.
TEST(JointPlots, TheScriptSetsEachPanelsRangeFromItsDataAndLimits) {
  const RobotModel scara = loadBuiltinModel("scara");
  std::string header = "time_s", row0 = "0", row1 = "0.001";
  for (int i = 0; i < scara.getNumJoints(); ++i) {
    header += ",q_" + scara.getJoint(i).name + ",limit_" + scara.getJoint(i).name;
    row0 += i == 2 ? ",0,-1" : ",0.5,0";
    row1 += i == 2 ? ",0.2,1" : ",0.5,0";
  }
  const std::string csv =
      test::writeTempFile("plot.csv", header + "\n" + row0 + "\n" + row1 + "\n");
  const std::string png = csv + ".png";
  std::string why;
  plotJointTrajectories(csv, png, scara, "t", &why);  // gnuplot may be absent: the script stays
  const std::string script = test::readFile(png + ".gp");
  // In shortest round-trip form (before: 17 digits, "0.20000000000000001" for the limit 0.2).
  EXPECT_NE(script.find(", 0.2 with lines dt 2"), std::string::npos) << script;
  const auto [lo, hi] = jointPlotYRange(0.0, 0.2, scara.getJoint(2));
  const std::string quill = "set yrange [" + shortestText(lo) + ":" + shortestText(hi) + "]";
  EXPECT_NE(script.find(quill), std::string::npos) << script;
  const auto [lo1, hi1] = jointPlotYRange(0.5, 0.5, scara.getJoint(0));
  const std::string shoulder = "set yrange [" + shortestText(lo1) + ":" + shortestText(hi1) + "]";
  EXPECT_NE(script.find(shoulder), std::string::npos) << script;
}

}  // namespace
}  // namespace haptictwin
