// The robot program's output formats (issue 17): the program CSV, the JointTrajectory and
// FollowJointTrajectory goal YAML (read back with yaml-cpp), the velocity plot (gnuplot).
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "haptictwin/io/gnuplot_run.hpp"
#include "haptictwin/program/joint_trajectory_yaml.hpp"
#include "haptictwin/program/program_csv.hpp"
#include "haptictwin/program/velocity_plot.hpp"
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"

namespace haptictwin {
namespace {

std::uint64_t bitsOf(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Numbers that break naive writers: 1/3 and 0.1 + 0.2 need 17 digits, 1e-300 an exponent, -0.0
// its sign, 2^53 + 1 (as a double: 2^53) 16 integer digits, 1.0 a '.' to stay a YAML float;
// 3 ns, whose 3 * 1e-9 is not 3 / 1e9 (the CSV's time is the one conversion, time_s()).
JointProgram awkwardProgram() {
  JointProgram p;
  p.joint_names = {"shoulder", "yes"};  // `yes` is a bool to YAML 1.1 unless quoted
  p.time_ns = {0, 3, 999'999'999, 1'000'000'001, 3'600'000'000'123};
  p.q = {1.0 / 3.0,          1e-300, -0.0,      9007199254740993.0, 0.1 + 0.2, 1.0, -2.5e-7,
         123456.78901234567, 1e6,    -1.0 / 7.0};
  p.source_time_s = {10.0, 10.000000003, 10.999999999, 11.000000001, 3610.000000000123};
  p.source_line = {2, 3, 4, 5, 6};
  return p;
}

// PyYAML's (ROS 2's `ros2 topic pub`) YAML 1.1 float: a '.', an exponent only with a sign. ROS 2's
// Python setters refuse a float64[] element that resolves to an int or a string.
const std::regex kYaml11Float(R"(^[-+]?[0-9][0-9_]*\.[0-9_]*([eE][-+][0-9]+)?$)");

// The JointTrajectory `t` (a yaml-cpp node) holds `p` with `offset_ns` added to every time.
void expectTrajectory(const YAML::Node& t, const JointProgram& p, std::int64_t offset_ns) {
  ASSERT_TRUE(t.IsMap());
  EXPECT_EQ(t["header"]["stamp"]["sec"].as<std::int64_t>(), 0);
  EXPECT_EQ(t["header"]["stamp"]["nanosec"].as<std::int64_t>(), 0);
  EXPECT_EQ(t["header"]["frame_id"].as<std::string>(), "");
  ASSERT_EQ(t["joint_names"].size(), p.numJoints());
  for (std::size_t j = 0; j < p.numJoints(); ++j) {
    EXPECT_EQ(t["joint_names"][j].as<std::string>(), p.joint_names[j]);
  }
  ASSERT_EQ(t["points"].size(), p.numPoints());
  for (std::size_t k = 0; k < p.numPoints(); ++k) {
    const YAML::Node point = t["points"][k];
    ASSERT_EQ(point["positions"].size(), p.numJoints()) << "point " << k;
    for (std::size_t j = 0; j < p.numJoints(); ++j) {
      const YAML::Node q = point["positions"][j];
      EXPECT_EQ(bitsOf(q.as<double>()), bitsOf(p.at(k, j)))
          << "point " << k << " joint " << j << ": " << q.Scalar();
      EXPECT_TRUE(std::regex_match(q.Scalar(), kYaml11Float)) << q.Scalar();
    }
    for (const char* empty : {"velocities", "accelerations", "effort"}) {
      EXPECT_TRUE(point[empty].IsSequence() && point[empty].size() == 0) << empty;
    }
    const std::int64_t ns = timeFromStart_ns(p, k, offset_ns);
    EXPECT_EQ(point["time_from_start"]["sec"].as<std::int64_t>(), ns / 1'000'000'000);
    EXPECT_EQ(point["time_from_start"]["nanosec"].as<std::int64_t>(), ns % 1'000'000'000);
  }
}

TEST(JointTrajectoryYaml, ReadsBackBitForBitWithTheStartOffset) {
  const JointProgram p = awkwardProgram();
  const std::int64_t offset_ns = 2'500'000'000;
  std::ostringstream out;
  writeJointTrajectoryYaml(out, p, offset_ns, "prog.yaml");
  const std::string text = out.str();
  EXPECT_EQ(
      text.rfind(std::string("# Send it: ros2 topic pub --once ") + kDefaultJointTrajectoryTopic +
                     " trajectory_msgs/msg/JointTrajectory \"$(cat prog.yaml)\"",
                 0),
      0u)
      << text;
  EXPECT_NE(text.find("\"yes\""), std::string::npos) << "a joint name left unquoted:\n" << text;
  expectTrajectory(YAML::Load(text), p, offset_ns);
}

TEST(JointTrajectoryYaml, GoalHoldsTheTrajectoryOnly) {
  const JointProgram p = awkwardProgram();
  std::ostringstream out;
  writeFollowJointTrajectoryGoalYaml(out, p, 7, "goal.yaml");
  const std::string text = out.str();
  EXPECT_EQ(text.rfind(std::string("# Send it: ros2 action send_goal ") +
                           kDefaultFollowJointTrajectoryAction +
                           " control_msgs/action/FollowJointTrajectory \"$(cat goal.yaml)\"",
                       0),
            0u)
      << text;
  const YAML::Node goal = YAML::Load(text);
  ASSERT_TRUE(goal.IsMap());
  EXPECT_EQ(goal.size(), 1u);
  expectTrajectory(goal["trajectory"], p, 7);
}

TEST(JointTrajectoryYaml, DurationSplitsAtTheInt32Bound) {
  JointProgram p = awkwardProgram();
  p.time_ns.back() = kMaxTimeFromStart_ns;
  const RosDuration d = timeFromStartDuration(p, p.numPoints() - 1, 0);
  EXPECT_EQ(d.sec, std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(d.nanosec, 999'999'999u);
}

// `what` throws std::runtime_error whose message contains `expected`, and writes nothing.
template <typename F>
void expectRefused(F what, const std::string& expected) {
  std::ostringstream out;
  try {
    what(out);
    ADD_FAILURE() << "not refused; wrote:\n" << out.str();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  EXPECT_EQ(out.str(), "") << "half-written";
}

TEST(JointTrajectoryYaml, RefusesTimesBeyondADurationNamingThePoint) {
  JointProgram p = awkwardProgram();
  expectRefused(
      [&](std::ostream& out) {
        writeJointTrajectoryYaml(out, p, 1 + kMaxTimeFromStart_ns - p.time_ns.back());
      },
      "point 4 (recording line 6, t = 3610.000000000123 s)");
  expectRefused([&](std::ostream& out) { writeFollowJointTrajectoryGoalYaml(out, p, -1); },
                "start time -0.000000001 s is outside");
  p.time_ns.back() = std::numeric_limits<std::int64_t>::max();  // no overflow with any offset
  expectRefused([&](std::ostream& out) { writeJointTrajectoryYaml(out, p, 0); }, "point 4");
}

// The CSV's fields of each line.
std::vector<std::vector<std::string>> csvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    rows.emplace_back();
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) rows.back().push_back(field);
  }
  return rows;
}

TEST(ProgramCsv, HeaderRowsAndExactNumbers) {
  const JointProgram p = awkwardProgram();
  std::ostringstream out;
  writeProgramCsv(out, p);
  const auto rows = csvRows(out.str());
  ASSERT_EQ(rows.size(), 1 + p.numPoints());
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time_s", "q_shoulder", "q_yes", "source_time_s"}));
  for (std::size_t k = 0; k < p.numPoints(); ++k) {
    const auto& row = rows[k + 1];
    ASSERT_EQ(row.size(), 2 + p.numJoints()) << "row " << k;
    const double expected_time = static_cast<double>(p.time_ns[k]) * 1e-9;
    EXPECT_EQ(bitsOf(std::strtod(row[0].c_str(), nullptr)), bitsOf(expected_time)) << row[0];
    for (std::size_t j = 0; j < p.numJoints(); ++j) {
      EXPECT_EQ(bitsOf(std::strtod(row[1 + j].c_str(), nullptr)), bitsOf(p.at(k, j))) << row[1 + j];
    }
    EXPECT_EQ(bitsOf(std::strtod(row.back().c_str(), nullptr)), bitsOf(p.source_time_s[k]));
  }
}

// A program whose joint a runs at 2 rad/s on segment 0 against a limit of 1 rad/s, and its
// retiming by hand: segment 0 twice as long, segment 1 unchanged.
struct PlotCase {
  JointProgram before;
  RetimedProgram retimed;
  std::vector<ProgramJointLimit> limits;
};

PlotCase plotCase() {
  PlotCase c;
  c.before.joint_names = {"a", "b"};
  c.before.time_ns = {0, 1'000'000'000, 2'000'000'000};
  c.before.q = {0.0, 0.0, 2.0, 0.25, 2.5, 0.5};
  c.before.source_time_s = {5.0, 6.0, 7.0};  // the plot's x: 0, 1, 2 s from the first
  c.before.source_line = {2, 3, 4};
  c.retimed.program = c.before;
  c.retimed.program.time_ns = {0, 2'000'000'000, 3'000'000'000};
  c.retimed.segment_factor = {2.0, 1.0};
  c.retimed.duration_before_s = 2.0;
  c.retimed.duration_after_s = 3.0;
  c.retimed.velocity_segments = 1;
  c.limits = {{"a", 1.0, 0.0, "URDF", "", ""}, {"b", 0.5, 0.0, "URDF", "", ""}};
  return c;
}

// Data blocks of a gnuplot data file (separated by two blank lines), as rows of numbers.
std::vector<std::vector<std::vector<double>>> dataBlocks(const std::string& data) {
  std::vector<std::vector<std::vector<double>>> blocks(1);
  std::istringstream in(data);
  std::string line;
  int blank = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blank == 2) blocks.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> row;
    double v;
    while (fields >> v) row.push_back(v);
    blocks.back().push_back(row);
  }
  return blocks;
}

bool haveGnuplot() {
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

std::uint32_t bigEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

TEST(VelocityPlot, RendersThePngAndTheRetimedSegmentsData) {
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not on PATH (tools/install-deps.sh installs it)";
  const PlotCase c = plotCase();
  VelocityPlotFiles files;
  std::string why;
  ASSERT_TRUE(renderVelocityPlot(c.before, c.retimed, c.limits, "out/velocity.png",
                                 "velocities: test", &files, &why))
      << why;
  ASSERT_GE(files.png.size(), 24u);
  EXPECT_EQ(files.png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(files.png.substr(12, 4), "IHDR");
  std::smatch size;
  ASSERT_TRUE(std::regex_search(files.script, size, std::regex("pngcairo size ([0-9]+),([0-9]+)")))
      << files.script;
  EXPECT_EQ(bigEndian32(files.png, 16), std::stoul(size[1].str()));
  EXPECT_EQ(bigEndian32(files.png, 20), std::stoul(size[2].str()));
  EXPECT_NE(files.script.find("set output 'out/velocity.png'"), std::string::npos);
  EXPECT_NE(files.script.find("'out/velocity.png.dat' index"), std::string::npos) << files.script;

  // Blocks: a before, a after, b before, b after, the retimed segments.
  const auto blocks = dataBlocks(files.data);
  ASSERT_EQ(blocks.size(), 5u) << files.data;
  for (std::size_t j = 0; j < 2; ++j) {
    for (std::size_t b = 0; b < 2; ++b) {
      const JointProgram& p = b == 0 ? c.before : c.retimed.program;
      const auto& steps = blocks[2 * j + b];
      ASSERT_EQ(steps.size(), p.numPoints());
      for (std::size_t k = 0; k < p.numPoints(); ++k) {
        // Both over the recording's time from the first waypoint (0, 1, 2 s), not the program's.
        EXPECT_EQ(steps[k],
                  (std::vector<double>{c.before.source_time_s[k] - 5.0,
                                       p.segmentVelocity(std::min<std::size_t>(k, 1), j)}))
            << "joint " << j << (b ? " after" : " before") << " point " << k;
      }
    }
  }
  EXPECT_EQ(blocks[0][0][1], 2.0);  // joint a before: twice its limit
  EXPECT_EQ(blocks[1][0][1], 1.0);  // after: at it
  // The retimed segment 0 shaded at its recording times [0, 1] s, factor 2.
  EXPECT_EQ(blocks[4], (std::vector<std::vector<double>>{{0.0, 1.0, 2.0}}));
  EXPECT_NE(files.script.find("velocities: test (program duration 2.000 s -> 3.000 s retimed)"),
            std::string::npos)
      << files.script;
  EXPECT_NE(files.script.find("set xrange [0:2]"), std::string::npos) << files.script;
  EXPECT_NE(files.script.find("recording time of the path (s)"), std::string::npos);
}

TEST(GnuplotCapture, OutputAboveTheBoundIsRefused) {
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not on PATH (tools/install-deps.sh installs it)";
  const std::string script = "set terminal pngcairo size 200,100\nplot x\n";
  std::string png, why;
  ASSERT_TRUE(runGnuplotCapturing(script, &png, &why)) << why;
  ASSERT_GT(png.size(), 1u);
  // One byte less than the plot takes: refused, nothing kept.
  EXPECT_FALSE(runGnuplotCapturing(script, &png, &why, png.size() - 1));
  EXPECT_TRUE(png.empty());
  EXPECT_NE(why.find("more than"), std::string::npos) << why;
}

TEST(GnuplotCapture, ATemporaryDirectoryWithAQuoteInItsName) {
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not on PATH (tools/install-deps.sh installs it)";
  std::string dir = ::testing::TempDir() + "ht'quote-XXXXXX";
  ASSERT_NE(::mkdtemp(&dir[0]), nullptr);
  const char* tmpdir = std::getenv("TMPDIR");
  const std::string saved = tmpdir ? tmpdir : "";
  ::setenv("TMPDIR", dir.c_str(), 1);
  std::string png, why;
  const bool drawn =
      runGnuplotCapturing("set terminal pngcairo size 200,100\nplot x\n", &png, &why);
  if (tmpdir) {
    ::setenv("TMPDIR", saved.c_str(), 1);
  } else {
    ::unsetenv("TMPDIR");
  }
  EXPECT_TRUE(drawn) << why;
  EXPECT_EQ(::rmdir(dir.c_str()), 0) << "the run left files in " << dir;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(GnuplotCapture, AFailingScriptGivesGnuplotsMessage) {
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not on PATH (tools/install-deps.sh installs it)";
  std::string out, why;
  EXPECT_FALSE(runGnuplotCapturing("plot no_such_function(x)\n", &out, &why));
  EXPECT_NE(why.find("gnuplot failed (exit 1)"), std::string::npos) << why;
  EXPECT_NE(why.find("no_such_function"), std::string::npos) << why;
}

TEST(VelocityPlot, MissingGnuplotIsAReasonNamingIt) {
  const PlotCase c = plotCase();
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", "/nonexistent-haptictwin-test", 1);
  VelocityPlotFiles files;
  std::string why;
  const bool drawn = renderVelocityPlot(c.before, c.retimed, c.limits, "v.png", "t", &files, &why);
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(drawn);
  EXPECT_NE(why.find("gnuplot not found on PATH"), std::string::npos) << why;
  EXPECT_TRUE(files.png.empty());
}

}  // namespace
}  // namespace haptictwin
