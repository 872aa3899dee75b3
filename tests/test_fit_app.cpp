// haptictwin-fit as a user runs it (docs/fit.md) and the node's reach check before the ramp: the
// verdict and exit code against the coverage, the outputs against each other, a session row by
// row, the search's recommendation against a rerun with it, and refusals that write nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app_test_support.hpp"
#include "fit_app.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "node_app.hpp"
#include "node_reach_check.hpp"

namespace haptictwin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct FitRun {
  int code = -1;
  std::string out, err;
};

FitRun runFit(const std::vector<std::string>& args) {
  const std::vector<const char*> argv = test::argvOf(args);
  std::ostringstream out, err;
  FitRun r;
  r.code = app::runFitApp(static_cast<int>(argv.size()), argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

TEST(FitApp, TheVerdictAndExitCodeFollowTheCoverageAndTheOutputsAgree) {
  const std::string dir = test::tempDir("fit-verdict");
  const FitRun first = runFit({"--model", "excavator", "--samples", "200", "-o", dir + "/a"});
  ASSERT_NE(first.code, 2) << first.err;
  const json j = readJson(dir + "/a.json");
  const double c = j["workspace"]["coverage"];
  ASSERT_GT(c, 0.0);
  ASSERT_LT(c, 1.0);
  EXPECT_EQ(first.code, c >= 0.95 ? 0 : app::kFitDoesNotFit);
  // The CSV: one row per sample, its reach column counted as the JSON counts.
  const auto rows = readCsv(dir + "/a.csv");
  ASSERT_EQ(rows.size(), 201u);
  const std::size_t reach = column(rows[0], "reach");
  ASSERT_LT(reach, rows[0].size());
  std::map<std::string, std::size_t> counted;
  for (std::size_t r = 1; r < rows.size(); ++r) ++counted[rows[r][reach]];
  for (const auto& [name, n] : j["workspace"]["counts"].items()) {
    EXPECT_EQ(counted[name], n.get<std::size_t>()) << name;
  }
  EXPECT_TRUE(fs::exists(dir + "/a.png"));
  EXPECT_NE(first.out.find("where it fails"), std::string::npos) << first.out;
  // At its own coverage the target is met; a sample more than that is not.
  EXPECT_EQ(runFit({"--model", "excavator", "--samples", "200", "--target-coverage",
                    std::to_string(c - 1e-9), "-o", dir + "/b"})
                .code,
            0);
  const FitRun above = runFit({"--model", "excavator", "--samples", "200", "--target-coverage",
                               std::to_string(c + 0.5 / 200), "-o", dir + "/c"});
  EXPECT_EQ(above.code, app::kFitDoesNotFit);
  EXPECT_NE(above.out.find("DOES NOT FIT"), std::string::npos) << above.out;
}

// A session of the UR16e on itself: every row reachable, the haptic robot's joints reproduce the
// session's; shifted by 0.4 m it is lost, and the first row lost is named by time and line.
TEST(FitApp, ASessionIsCheckedRowByRowAndTheFirstLostRowIsNamed) {
  const std::string dir = test::tempDir("fit-session");
  const RobotModel ur16e = loadBuiltinModel("ur16e");
  const Eigen::VectorXd home = getHomeConfiguration(getBuiltinModel("ur16e"), ur16e);
  {
    std::ofstream csv(dir + "/s.csv");
    csv.precision(17);
    csv << "time_s";
    for (const Joint& jt : ur16e.getJoints()) csv << ",q_" << jt.name;
    csv << "\n";
    for (int k = 0; k <= 200; ++k) {
      csv << 0.01 * k;
      for (int i = 0; i < 6; ++i) csv << "," << home(i) + 0.5 * std::sin(0.02 * k * (1 + 0.2 * i));
      csv << "\n";
    }
  }
  const FitRun ok = runFit(
      {"--model", "ur16e", "--session", dir + "/s.csv", "--samples", "0", "-o", dir + "/ok"});
  ASSERT_EQ(ok.code, 0) << ok.err << ok.out;
  const json j = readJson(dir + "/ok.json");
  EXPECT_EQ(j["session"]["rows"], 201);
  EXPECT_EQ(j["session"]["coverage"], 1.0);
  EXPECT_FALSE(fs::exists(dir + "/ok.csv"));  // no samples, no workspace CSV
  const auto rows = readCsv(dir + "/ok.session.csv");
  ASSERT_EQ(rows.size(), 202u);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][column(rows[0], "reach")], "reachable") << "row " << r;
  }

  const FitRun lost = runFit({"--model", "ur16e", "--session", dir + "/s.csv", "--samples", "0",
                              "--X_HR", "0,0,0.4,0,0,0", "-o", dir + "/lost"});
  EXPECT_EQ(lost.code, app::kFitDoesNotFit) << lost.err << lost.out;
  const json l = readJson(dir + "/lost.json");
  ASSERT_TRUE(l["session"].contains("first_lost")) << l.dump(2);
  const std::size_t line = l["session"]["first_lost"]["line"];
  EXPECT_NE(lost.out.find("s.csv:" + std::to_string(line)), std::string::npos) << lost.out;
  // The rows before it were reachable, that one not.
  const auto lost_rows = readCsv(dir + "/lost.session.csv");
  const std::size_t reach = column(lost_rows[0], "reach");
  for (std::size_t r = 1; r < line - 1; ++r) EXPECT_EQ(lost_rows[r][reach], "reachable") << r;
  EXPECT_NE(lost_rows[line - 1][reach], "reachable");

  // A node's or batch job's sidecar records the placement: taken unless --X_HR is given.
  std::ofstream(dir + "/s.json") << R"({"model_file": "builtin:ur16e", "parameters": )"
                                 << R"({"X_HR": "0,0,0.4,0,0,0", "X_EF": "0,0,0,0,0,0"}})";
  const FitRun recorded =
      runFit({"--session", dir + "/s.csv", "--samples", "0", "-o", dir + "/recorded"});
  EXPECT_EQ(recorded.code, app::kFitDoesNotFit) << recorded.err << recorded.out;
  EXPECT_EQ(readJson(dir + "/recorded.json")["X_HR"], "0,0,0.4,0,0,0");
  const FitRun given = runFit({"--session", dir + "/s.csv", "--samples", "0", "--X_HR",
                               "0,0,0,0,0,0", "-o", dir + "/given"});
  EXPECT_EQ(given.code, 0) << given.err << given.out;
  EXPECT_NE(given.out.find("the session was recorded at --X_HR 0,0,0.4,0,0,0"), std::string::npos)
      << given.out;
}

// The recommendation, typed back as --scale and --X_HR, gives the coverage the search confirmed.
TEST(FitApp, TheSearchsRecommendationGivesWhatItSaysOnARerun) {
  const std::string dir = test::tempDir("fit-search");
  const FitRun s =
      runFit({"--model", "excavator", "--samples", "150", "--search", "--search-scales", "0.05",
              "--search-samples", "40", "--search-resolution", "0.1", "--search-resolution-yaw",
              "0.5", "--plot", "false", "-o", dir + "/s"});
  ASSERT_NE(s.code, 2) << s.err;
  const json j = readJson(dir + "/s.json");
  ASSERT_TRUE(j["search"].contains("recommended")) << j.dump(2);
  const json& rec = j["search"]["recommended"];
  const std::string X_HR = rec["X_HR"];
  EXPECT_NE(s.out.find("--X_HR " + X_HR), std::string::npos) << s.out;
  const FitRun again = runFit({"--model", "excavator", "--samples", "150", "--scale", "0.05",
                               "--X_HR", X_HR, "--plot", "false", "-o", dir + "/again"});
  const json a = readJson(dir + "/again.json");
  EXPECT_EQ(a["workspace"]["coverage"].get<double>(), rec["coverage"].get<double>());
}

TEST(FitApp, BadInputIsRefusedNamingItAndWritesNothing) {
  const std::string dir = test::tempDir("fit-refused");
  const std::string out = dir + "/x";
  const auto refused = [&](const std::vector<std::string>& args, const std::string& says) {
    std::vector<std::string> all = args;
    all.insert(all.end(), {"-o", out});
    try {
      const FitRun r = runFit(all);
      ADD_FAILURE() << "accepted (exit " << r.code << "): " << r.out;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_TRUE(fs::is_empty(dir)) << says;
  };
  refused({"--search", "--search-x", "1,0"}, "--search-x");
  refused({"--search-x", "0,1"}, "without --search");
  refused({"--samples", "0"}, "nothing to check");
  refused({"--haptic-robot", dir + "/none.urdf"}, "none.urdf");
  refused({"--search", "--search-scales", "0.1,-1"}, "--search-scales");
  refused({"--ik-max-condition", "0.5"}, "--ik-max-condition");
  refused({"--samples", "3000000"}, "--samples");
  // The session given as the output: that input would be destroyed.
  const std::string session =
      "time_s,q_shoulder_pan_joint,q_shoulder_lift_joint,q_elbow_joint,"
      "q_wrist_1_joint,q_wrist_2_joint,q_wrist_3_joint\n"
      "0,0,-1.5,1.5,-1.5,-1.5,0\n0.1,0,-1.5,1.5,-1.5,-1.5,0.1\n";
  std::ofstream(dir + "/x.session.csv") << session;
  try {
    runFit({"--model", "ur16e", "--session", out + ".session.csv", "-o", out});
    ADD_FAILURE() << "an output over the input was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("destroy"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::readFile(out + ".session.csv"), session);
}

TEST(NodeReachCheck, ATwinOutOfTheHapticRobotsReachIsRefusedBeforeAnythingExists) {
  const std::string dir = test::tempDir("node-reach");
  const std::vector<std::string> args = {"--haptic-robot", "ur16e", "--X_HR",   "1.5,0,0,0,0,0",
                                         "--duration",     "0.1",   "--output", dir + "/run.csv"};
  const std::vector<const char*> argv = test::argvOf(args);
  app::NodeOptions o;
  std::ostringstream out;
  ASSERT_TRUE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  ASSERT_TRUE(app::reachCheckRobot(o).has_value());
  std::atomic<bool> stop{false};
  try {
    app::runNode(o, stop, out);
    ADD_FAILURE() << "the node ran";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("beyond the reach"), std::string::npos) << m;
    EXPECT_NE(m.find("--X_HR"), std::string::npos) << m;
    EXPECT_NE(m.find("1.115"), std::string::npos) << m;  // the UR16e's reach bound, in m
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(NodeReachCheck, ItRunsWhenTheHapticRobotsModelIsKnownAndOnlyThen) {
  const auto robotFor = [](const std::vector<std::string>& args) {
    const std::vector<const char*> argv = test::argvOf(args);
    app::NodeOptions o;
    std::ostringstream out;
    app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out);
    return app::reachCheckRobot(o);
  };
  EXPECT_FALSE(robotFor({}).has_value());  // the simulated device has no model
  // Options of a check that does not run are refused.
  EXPECT_NE(test::nodeErrorFor({"--ik-max-condition", "50"}).find("without --haptic-robot"),
            std::string::npos);
  // One model: --haptic-robot is also the joint states' model, so the Panda's base must be the
  // ROS 2 base frame (docs/ros2.md), and that one is checked.
  EXPECT_NE(test::nodeErrorFor({"--device", "ros2", "--haptic-robot", "panda"})
                .find("--ros2-base-frame 'base' is not the base of the haptic robot's model "
                      "'panda'"),
            std::string::npos);
  const auto panda =
      robotFor({"--device", "ros2", "--haptic-robot", "panda", "--ros2-base-frame", "panda_link0"});
  ASSERT_TRUE(panda.has_value());
  EXPECT_EQ(panda->model, "panda");
  EXPECT_FALSE(robotFor({"--device", "ros2", "--ros2-pose-source", "pose"}).has_value());
  const auto ros2 = robotFor({"--device", "ros2"});
  ASSERT_TRUE(ros2.has_value());
  EXPECT_EQ(ros2->model, "ur16e");
  // Reachable: the line names the margin and the condition number.
  const RobotModel ur16e = loadBuiltinModel("ur16e");
  const std::string line =
      app::checkInitialReach(HapticRobotSpec{}, IkSettings{},
                             ur16e.calcX_RE(getHomeConfiguration(getBuiltinModel("ur16e"), ur16e)));
  EXPECT_NE(line.find("condition number"), std::string::npos) << line;
}

}  // namespace
}  // namespace haptictwin
