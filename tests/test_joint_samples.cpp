// Reading a recorded session back for a robot program (joint_samples.hpp): a real haptictwin-run
// CSV round-trips, and every bad input is refused naming file:line, the column and the joint.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/program/joint_program.hpp"
#include "haptictwin/program/joint_samples.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/twin.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

const RobotModel& scara() {
  static const RobotModel m = loadBuiltinModel("scara");
  return m;
}

// "time_s,q_<j0>,...": scara's header, with `extra` appended.
std::string header(const std::string& extra = "") {
  std::string h = "time_s";
  for (const Joint& j : scara().getJoints()) h += ",q_" + j.name;
  return h + extra + "\n";
}

std::string row(const std::string& t, const std::string& q = "0") {
  std::string r = t;
  for (int j = 0; j < scara().getNumJoints(); ++j) r += "," + q;
  return r + "\n";
}

JointSamples read(const std::string& text, std::size_t max_rows = kMaxSessionCsvRows) {
  std::istringstream in(text);
  return readJointSamples(in, "s.csv", scara(), max_rows);
}

// The message of reading `text`, which must fail.
std::string errorOf(const std::string& text, std::size_t max_rows = kMaxSessionCsvRows) {
  try {
    read(text, max_rows);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

#define EXPECT_HAS(text, part)                               \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "no '" << (part) << "' in: " << (text)

TEST(JointSamples, ARealHaptictwinRunCsvReadsBackToTheSameQ) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("scara"), *model));
  TrajectoryRecorder rec(*model, 200);
  ScriptedWrench script;
  for (int k = 0; k < 150; ++k) {
    const Vector6d w = script.calcWrench_F_H(k * 1e-3);
    twin.step(1e-3, w);
    rec.record(twin, w);
  }
  std::ostringstream csv;
  writeTrajectoryCsv(csv, rec);
  std::istringstream in(csv.str());
  const JointSamples s = readJointSamples(in, "run.csv", *model);
  ASSERT_EQ(s.numRows(), rec.getNumRows());
  ASSERT_EQ(s.numJoints(), 4u);
  const int t_col = rec.findColumn("time_s");
  for (std::size_t r = 0; r < s.numRows(); ++r) {
    EXPECT_EQ(s.time_s[r], rec.get(r, t_col));
    EXPECT_EQ(s.line[r], r + 2);
    for (std::size_t j = 0; j < 4; ++j) {
      EXPECT_EQ(s.at(r, j), rec.get(r, rec.findColumn("q_" + model->getJoint(int(j)).name)));
    }
  }
}

TEST(JointSamples, OtherColumnsInAnyOrderBlankLinesCrlfAndABomAreAccepted) {
  const std::vector<std::string> names = {"scara_joint1", "scara_joint2", "scara_joint3",
                                          "scara_joint4"};
  ASSERT_EQ(scara().getJoints()[0].name, names[0]);
  const JointSamples s = read(
      "\xEF\xBB\xBFqd_x,q_scara_joint4,time_s,q_scara_joint1,q_scara_joint2,"
      "q_scara_joint3\r\n9,4,0,1,2,3\r\n\r\n9,40,0.5,10,20,30\r\n");
  ASSERT_EQ(s.numRows(), 2u);
  EXPECT_EQ(s.joint_names, names);
  EXPECT_EQ(s.q, (std::vector<double>{1, 2, 3, 4, 10, 20, 30, 40}));
  EXPECT_EQ(s.line, (std::vector<std::uint64_t>{2, 4}));
  EXPECT_EQ(s.source, "s.csv");
}

TEST(JointSamples, EveryBadInputIsNamed) {
  EXPECT_HAS(errorOf(""), "s.csv: empty file");
  EXPECT_HAS(errorOf("x,q_scara_joint1\n"), "s.csv:1: no column 'time_s'");
  const std::string missing = errorOf("time_s,q_scara_joint1,q_scara_joint2,q_scara_joint4\n");
  EXPECT_HAS(missing, "s.csv:1: no column 'q_scara_joint3' for joint 'scara_joint3'");
  const std::string unknown = errorOf(header(",q_scara_jiont5"));
  EXPECT_HAS(unknown, "s.csv:1: column 6: 'q_scara_jiont5' is not a joint of 'scara'");
  EXPECT_HAS(unknown, "did you mean");
  EXPECT_HAS(unknown, "its joints: q_scara_joint1, q_scara_joint2");
  EXPECT_HAS(errorOf(header(",q_scara_joint2")),
             "column 'q_scara_joint2' is repeated (columns 3 and 6)");
  EXPECT_HAS(errorOf("time_s,time_s" + header().substr(6)), "column 'time_s' is repeated");
  EXPECT_HAS(errorOf(header() + row("0") + "0.1,nan,0,0,0\n"),
             "s.csv:3: joint 'scara_joint1', column 'q_scara_joint1': 'nan' is not finite");
  EXPECT_HAS(errorOf(header() + row("0") + "0.1,0,0,0,inf\n"),
             "s.csv:3: joint 'scara_joint4', column 'q_scara_joint4': 'inf' is not finite");
  EXPECT_HAS(errorOf(header() + row("0") + "0.1,0,x,0,0\n"),
             "column 'q_scara_joint2': 'x' is not a number");
  EXPECT_HAS(errorOf(header() + row("inf")), "s.csv:2: column 'time_s': 'inf' is not finite");
  EXPECT_HAS(errorOf(header() + row("0.2") + "\n" + row("0.1")),
             "s.csv:4: time_s 0.1 s does not increase (line 2: 0.2 s)");
  EXPECT_HAS(errorOf(header() + row("0.2") + row("0.2")),
             "s.csv:3: time_s 0.2 s does not increase");
  EXPECT_HAS(errorOf(header() + row("-0.1")), "s.csv:2: time_s -0.1 s is negative");
  EXPECT_HAS(errorOf(header() + row("0") + "0.1,0,0,0\n"), "s.csv:3: 4 fields, expected 5");
  EXPECT_HAS(errorOf(header() + row("0") + std::string("0.1,0,0\0,0,0\n", 13)),
             "s.csv:3: NUL byte");
  EXPECT_HAS(errorOf(header() + std::string(kMaxSessionCsvLineBytes + 1, '0') + "\n"),
             "s.csv:2: line longer than 65536 bytes");
  EXPECT_HAS(errorOf(header() + row("0") + row("1") + row("2"), 2),
             "s.csv:4: more than 2 data rows");
  EXPECT_HAS(errorOf(header() + row("0")), "s.csv: 1 data row(s): a program needs at least 2");
  EXPECT_HAS(errorOf(header()), "s.csv: 0 data row(s)");
}

TEST(JointSamples, AMissingFileIsNamed) {
  try {
    readJointSamples(test::tempDir("joint_samples") + "/none.csv", scara());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_HAS(e.what(), "none.csv: no such file");
  }
}

// The program of a recording: its waypoints, times in ns from the first row, the source lines.
TEST(JointProgram, StartsAtZeroInNanosecondsAndKeepsTheSourceRows) {
  const JointSamples s =
      read(header() + row("1.5", "0") + row("1.75", "0.25") + row("2", "0.5") + row("2.5", "0.1"));
  const JointProgram p = makeJointProgram(s, 1e-6);
  EXPECT_EQ(p.time_ns, (std::vector<std::int64_t>{0, 500'000'000, 1'000'000'000}));
  EXPECT_EQ(p.source_time_s, (std::vector<double>{1.5, 2, 2.5}));
  EXPECT_EQ(p.source_line, (std::vector<std::uint64_t>{2, 4, 5}));
  EXPECT_EQ(p.at(1, 3), 0.5);
  EXPECT_EQ(p.joint_names, s.joint_names);
}

TEST(JointProgram, RowsLessThanOneNanosecondApartOrTooLateAreRefusedNamingTheLines) {
  auto error = [](const JointSamples& s) {
    try {
      makeJointProgram(s, 0.0);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << "accepted";
    return std::string();
  };
  EXPECT_HAS(error(read(header() + row("0") + row("1e-10", "1"))),
             "s.csv:3: waypoints less than 1 ns apart (line 2 at 0 s, this line at 1e-10 s)");
  EXPECT_HAS(error(read(header() + row("1") + row("1000001.5", "1"))),
             "s.csv:3: time_s 1000001.5 s is 1000000.5 s after the first row (line 2), above the "
             "longest program, 1e+06 s");
  EXPECT_THROW(makeJointProgram(read(header() + row("0") + row("1")), -1.0), std::invalid_argument);
  EXPECT_THROW(makeJointProgram(read(header() + row("0") + row("1")), NAN), std::invalid_argument);
}

}  // namespace
}  // namespace haptictwin
