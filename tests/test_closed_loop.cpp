// The closed loop (hand -> sensor -> twin -> setpoint -> haptic robot) with the apps' own
// scenarios (apps/*/*.ini), shortened.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <sstream>

#include "closed_loop_app.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

app::ClosedLoopScenario loadScenario(const std::string& app, std::vector<std::string> args) {
  const std::string ini =
      test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/apps/" + app + "/" + app + ".ini");
  args.insert(args.begin(), "test");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app::ClosedLoopScenario s;
  std::ostringstream out;
  EXPECT_TRUE(app::parseScenario(static_cast<int>(argv.size()), argv.data(), ini, s, out, ""));
  return s;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

class AppScenario : public ::testing::TestWithParam<std::string> {};

// Each app's scenario, 8 s: bounded, every limit respected, no input refused, the haptic robot
// tracks within a few centimetres (its 10 Hz dynamics at hand speeds).
TEST_P(AppScenario, RunsClosedLoopBoundedAndWithinLimits) {
  const app::ClosedLoopScenario s = loadScenario(GetParam(), {"--duration", "8"});
  const app::SessionResult r = app::runSession(s, 40.0, 4.0, "", nullptr);
  EXPECT_EQ(r.steps, 8000u);
  EXPECT_EQ(r.refused_steps, 0u);
  EXPECT_LE(r.max_limit_violation, 1e-9);
  EXPECT_LT(r.max_speed, 10.0);
  double worst = 0.0;
  for (double e : r.errors.translation_m) worst = std::max(worst, e);
  EXPECT_TRUE(std::isfinite(worst));
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(r.end_effector_travel_m + worst, 1e-3) << "the hand did not move the handle";
}

INSTANTIATE_TEST_SUITE_P(EveryApp, AppScenario, ::testing::Values("excavator", "scara", "panda"),
                         [](const auto& param_info) { return param_info.param; });

// The closed-loop apps and haptictwin-run refuse a bad --duration with one message (they said
// "--duration must be > 0 s" and "--duration: nan s: must be > 0 s").
TEST(ClosedLoop, ABadDurationIsRefusedWithTheSessionDurationMessage) {
  for (const char* duration : {"0", "-1"}) {
    const std::string expected = "--duration: " + app::sessionDurationProblem(std::stod(duration));
    const std::vector<const char*> argv = {"test", "--duration", duration};
    app::ClosedLoopScenario s;
    std::ostringstream out;
    try {
      app::parseScenario(3, argv.data(), "", s, out, "");
      ADD_FAILURE() << "--duration " << duration << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
  }
  // Not a number: refused by the one number parser, as haptictwin-run refuses it.
  const std::vector<const char*> argv = {"test", "--duration", "nan"};
  app::ClosedLoopScenario s;
  std::ostringstream out;
  try {
    app::parseScenario(3, argv.data(), "", s, out, "");
    ADD_FAILURE() << "--duration nan was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--duration: 'nan' is not a finite number");
  }
}

TEST(ClosedLoop, ExcavatorScenarioHitsLimitsFromTheStart) {
  const app::ClosedLoopScenario s = loadScenario("excavator", {"--duration", "10"});
  const app::SessionResult r = app::runSession(s, 40.0, 5.0, "", nullptr);
  // stick (index 2) fully open from 1.3 s; the boom (1) reaches its lower limit near 8.9 s.
  EXPECT_GT(r.steps_at_lower[2], 5000u);
  EXPECT_GT(r.steps_at_lower[1], 0u);
}

// With zero operator force (the hand pulls for 2 s, then lets go) the loop comes to rest: the
// twin's joints and the haptic robot stop.
TEST(ClosedLoop, ComesToRestWithoutOperatorForce) {
  app::ClosedLoopScenario s = loadScenario("panda", {"--duration", "20", "--release", "2"});
  const app::SessionResult r = app::runSession(s, 20.0, 2.0, "", nullptr);
  EXPECT_LT(r.final_twin_speed, 1e-4);
  EXPECT_LT(r.errors.translation_m.back(), 1e-5);  // the robot has caught up with the setpoint
}

// Sensor noise of 0.5 N sigma per axis, handle released from the start, 10 s at 1 kHz. Far from
// limits the twin is a damped mass: the handle's drift is the noise integrated through the
// Cartesian damping, x = (1/d) * integral(F dt), whose standard deviation per axis is
// sigma_F * sqrt(T * dt) / d_cart,p = 0.5 * sqrt(10 * 1e-3) / 17 = 2.9 mm (the joint damping
// only reduces it). Bound: 4 standard deviations of the 3-D norm, 4 * sqrt(3) * 2.9 = 20 mm.
TEST(ClosedLoop, SensorNoiseMakesTheReleasedHandleDriftLittle) {
  const app::ClosedLoopScenario s =
      loadScenario("panda", {"--duration", "10", "--release", "0", "--sensor-noise-force", "0.5"});
  const app::SessionResult r = app::runSession(s, 40.0, 4.0, "", nullptr);
  std::cout << "[ measure  ] drift under 0.5 N noise over 10 s: " << r.end_effector_travel_m * 1e3
            << " mm\n";
  EXPECT_LT(r.end_effector_travel_m, 0.020);
  EXPECT_GT(r.end_effector_travel_m, 1e-5);  // the noise does reach the twin
}

// The tracking error falls when F_max falls (paper Fig. 7), on a 15 s seeded run.
TEST(ClosedLoop, TrackingErrorFallsWithTheForceLimit) {
  const app::ClosedLoopScenario s = loadScenario("panda", {"--duration", "15"});
  const app::SessionResult low = app::runSession(s, 10.0, 1.0, "F10", nullptr);
  const app::SessionResult high = app::runSession(s, 40.0, 4.0, "F40", nullptr);
  std::cout << "[ measure  ] mean tracking error F_max 10 N: "
            << mean(low.errors.translation_m) * 1e3 << " mm, "
            << mean(low.errors.rotation_rad) * 180 / M_PI
            << " deg; 40 N: " << mean(high.errors.translation_m) * 1e3 << " mm, "
            << mean(high.errors.rotation_rad) * 180 / M_PI << " deg\n";
  EXPECT_LT(mean(low.errors.translation_m), mean(high.errors.translation_m));
  EXPECT_LT(mean(low.errors.rotation_rad), mean(high.errors.rotation_rad));
}

// Refused when the options are parsed (option_tables), before any session, naming the option.
TEST(ClosedLoop, BadScenarioInputIsNamed) {
  auto errorOf = [](const std::string& app, std::vector<std::string> args) -> std::string {
    try {
      loadScenario(app, std::move(args));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(errorOf("panda", {"--target", "dance"}),
            "--target: 'dance' (known: waypoints, random)");
  EXPECT_EQ(errorOf("excavator", {"--waypoint", "1,2,3"}),
            "--waypoint: expected 7 numbers, got 3 in '1,2,3'");
}

// Every session's outputs are staged before the first session (issue 14): a path that cannot be
// written (here the second session's CSV is a directory) fails before any session runs, so no
// session's work is lost and none is published.
TEST(ClosedLoop, EverySessionsOutputsAreStagedBeforeTheFirstSession) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("ht_closed_loop_stage_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "t_F40.csv");
  const std::string ini =
      test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/apps/scara/scara.ini");
  const std::string out_dir = dir.string();
  const std::vector<const char*> argv = {"test",          "--name",     "t",    "--output-dir",
                                         out_dir.c_str(), "--duration", "0.01", "--max-hand-force",
                                         "10,40",         "--plots",    "false"};
  EXPECT_EQ(app::runClosedLoopApp(static_cast<int>(argv.size()), const_cast<char**>(argv.data()),
                                  "test", "", ini),
            2);
  EXPECT_FALSE(std::filesystem::exists(dir / "t_F10.csv")) << "the first session ran";
  EXPECT_FALSE(std::filesystem::exists(dir / "t_F10.json")) << "the first session ran";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find("haptictwin-partial"), std::string::npos)
        << entry.path();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace haptictwin
