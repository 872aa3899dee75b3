// The waypoint CSV of haptictwin-batch (--waypoint-tolerance): one column per joint, only the
// rows the tolerance keeps, at full precision.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "haptictwin/model/builtin_models.hpp"
#include "waypoints.hpp"

using namespace haptictwin;

TEST(WaypointsCsv, KeepsTheRowsOffTheLineWithEveryJointAtFullPrecision) {
  const RobotModel model = loadBuiltinModel("scara");
  const std::size_t n = static_cast<std::size_t>(model.getNumJoints());
  // Four rows: row 1 lies on the line from row 0 to row 2 (dropped), row 3 bends away (kept).
  const std::vector<double> times = {0.0, 0.5, 1.0, 1.5};
  std::vector<double> q;
  const std::vector<double> joint0 = {0.0, 0.25, 0.5, 0.1};
  for (std::size_t row = 0; row < times.size(); ++row) {
    for (std::size_t j = 0; j < n; ++j) q.push_back(j == 0 ? joint0[row] : 0.0);
  }
  std::ostringstream out;
  app::writeWaypointsCsv(out, model, times, q, 1e-6);

  std::string expected = "time_s";
  for (const Joint& j : model.getJoints()) expected += ",q_" + j.name;
  expected += "\n";
  auto row = [&](const std::string& t, const std::string& q0) {
    std::string line = t + "," + q0;
    for (std::size_t j = 1; j < n; ++j) line += ",0";
    return line + "\n";
  };
  expected += row("0", "0") + row("1", "0.5") + row("1.5", "0.10000000000000001");
  EXPECT_EQ(out.str(), expected);
}

TEST(WaypointsCsv, ALooseToleranceKeepsOnlyTheEnds) {
  const RobotModel model = loadBuiltinModel("scara");
  const std::size_t n = static_cast<std::size_t>(model.getNumJoints());
  const std::vector<double> times = {0.0, 1.0, 2.0};
  std::vector<double> q(3 * n, 0.0);
  q[n] = 0.01;  // joint 0 at row 1: within 0.1 of the line
  std::ostringstream out;
  app::writeWaypointsCsv(out, model, times, q, 0.1);
  std::istringstream lines(out.str());
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);  // the header, t = 0 and t = 2
  EXPECT_EQ(rows[1].substr(0, 2), "0,");
  EXPECT_EQ(rows[2].substr(0, 2), "2,");
}
