// Numeric command-line values: counts and shards parsed strictly (no wrap of "-1" into an
// unsigned), and the twin, robot and hand options checked against one range table, each refusal
// naming the option, the value and the accepted range.
#include <gtest/gtest.h>

#include <unistd.h>

#include <boost/program_options.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app_options.hpp"
#include "app_test_support.hpp"
#include "closed_loop_app.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "node_app.hpp"
#include "option_ranges.hpp"
#include "option_tables_node.hpp"
#include "simulation_options.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

namespace po = boost::program_options;

using test::argvOf;
using test::nodeErrorFor;

// What parsing and notifying `args` against the twin, model, robot and hand options throws ("" if
// nothing).
std::string errorFor(const std::vector<std::string>& args) {
  app::ClosedLoopScenario s;  // the model, twin, robot, hand and motion tables
  po::options_description desc = app::describeScenario(s);
  const std::vector<const char*> argv = argvOf(args);
  try {
    po::variables_map vm;  // the tools' own parse (command_line.hpp)
    app::parseCommandLine(static_cast<int>(argv.size()), argv.data(), desc, vm);
    app::notifyOptions(desc, vm, {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string countError(const std::string& text) {
  try {
    app::parseCount("threads", text, 1, app::kMaxThreads);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string shardError(const std::string& text) {
  try {
    app::parseShard(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(OptionRanges, ThreadCountsAreWholeNumbersWithinTheBound) {
  EXPECT_EQ(app::parseCount("threads", "8", 1, app::kMaxThreads), 8u);
  EXPECT_EQ(app::parseCount("threads", "1024", 1, app::kMaxThreads), 1024u);
  EXPECT_EQ(countError("-1"), "--threads: '-1' is not a whole number (accepted: [1, 1024])");
  EXPECT_EQ(countError("4294967295"),
            "--threads: '4294967295' is outside the accepted range [1, 1024]");
  EXPECT_EQ(countError("99999999999999999999999"),
            "--threads: '99999999999999999999999' is outside the accepted range [1, 1024]");
  EXPECT_EQ(countError("0"), "--threads: '0' is outside the accepted range [1, 1024]");
  for (const char* bad : {"+3", " 3", "3x", "1.5", "1e3", ""}) {
    EXPECT_NE(countError(bad).find("is not a whole number"), std::string::npos) << bad;
  }
}

TEST(OptionRanges, ShardsAreStrictAndBounded) {
  const app::Shard s = app::parseShard("3/10");
  EXPECT_EQ(s.index, 3u);
  EXPECT_EQ(s.count, 10u);
  EXPECT_EQ(shardError("0/4294967296"),
            "--shard: '4294967296' is outside the accepted range [1, 1000000]");
  EXPECT_EQ(shardError("5/3"),
            "--shard: '5/3': the index 5 must be below the count 3 (shards are 0 to N-1)");
  EXPECT_EQ(shardError("-1/2"), "--shard: '-1' is not a whole number (accepted: [0, 999999])");
  EXPECT_EQ(shardError("1"), "--shard: expected i/N (0 <= i < N), got '1'");
  for (const char* bad : {"a/b", "1/2x", "1/2/3", "/2", "1/", "1 /2"}) {
    EXPECT_NE(shardError(bad).find("is not a whole number"), std::string::npos) << bad;
  }
}

TEST(OptionRanges, NegativeNonFiniteAndHugeValuesAreRefusedNamingOptionAndRange) {
  EXPECT_EQ(errorFor({"--m-main", "-1"}),
            "--m-main: -1 kg is outside the accepted range (0, 1e+06] kg");
  EXPECT_EQ(errorFor({"--I-other", "nan"}),
            "--I-other: 'nan' is not a finite number (accepted: (0, 1e+06] kg m^2)");
  EXPECT_EQ(errorFor({"--d-joint", "inf"}),
            "--d-joint: 'inf' is not a finite number (accepted: [0, 1e+06] N m s/rad (N s/m))");
  EXPECT_EQ(errorFor({"--scale", "1e300"}),
            "--scale: 1e+300 is outside the accepted range [0.001, 1000] (or 0: the default)");
  EXPECT_EQ(errorFor({"--X_HR", "0,2e6,0,0,0,0"}),
            "--X_HR: x, y, z is 2e+06 m from the origin, beyond 1e+06 m");
  EXPECT_EQ(errorFor({"--X_EF", "1e306,0,0,0,0,0"}),
            "--X_EF: x, y, z is 1e+306 m from the origin, beyond 1e+06 m");
  EXPECT_EQ(errorFor({"--robot-delay", "-4"}),
            "--robot-delay: -4 ms is outside the accepted range [0, 1000] ms");
  EXPECT_EQ(errorFor({"--release", "-1"}),
            "--release: -1 s is negative: give a time >= 0 s, never, or a percentage of the "
            "duration such as 80%");
  EXPECT_EQ(errorFor({"--random-bandwidth", "0.05"}),
            "--random-bandwidth: 0.05 Hz is outside the accepted range (0.05, 1000] Hz");
  EXPECT_EQ(errorFor({"--seed", "-1"}),
            "--seed: '-1' is not a whole number (accepted: [0, 4294967295])");
  EXPECT_EQ(errorFor({"--sensor-seed", "4294967296"}),
            "--sensor-seed: '4294967296' is outside the accepted range [0, 4294967295]");
}

// One number parser for every table option, as strict as Boost's was on the command line: the
// whole text in decimal or scientific notation; hexadecimal, blanks and signs doubled refused.
TEST(OptionRanges, ANumberIsTheWholeTextInDecimalOrScientificNotation) {
  for (const char* bad : {"0x1e", " 30", "30 ", "30kg", "+-30", "++30", "", "1e", "."}) {
    EXPECT_NE(errorFor({"--m-main", bad}).find("is not a finite number"), std::string::npos)
        << "'" << bad << "': " << errorFor({"--m-main", bad});
  }
  for (const char* good : {"30", "+30", "30.", "3e1", "3E+1", ".5e2", "0030"}) {
    EXPECT_EQ(errorFor({"--m-main", good}), "") << good;
  }
}

TEST(OptionRanges, TheNodesLoopOptionsAreRefusedNamingOptionValueAndRange) {
  EXPECT_EQ(nodeErrorFor({"--rate", "1e300"}),
            "--rate: 1e+300 Hz is outside the accepted range [1, 10000] Hz");
  EXPECT_EQ(nodeErrorFor({"--rate", "nan"}),
            "--rate: 'nan' is not a finite number (accepted: [1, 10000] Hz)");
  EXPECT_EQ(nodeErrorFor({"--duration", "inf"}),
            "--duration: 'inf' is not a finite number (accepted: [0, 604800] s)");
  EXPECT_EQ(nodeErrorFor({"--duration", "-1"}),
            "--duration: -1 s is outside the accepted range [0, 604800] s");
  EXPECT_EQ(nodeErrorFor({"--ring", "-1"}),
            "--ring: '-1' is not a whole number (accepted: [1024, 524288])");
  EXPECT_EQ(nodeErrorFor({"--ring", "1e9"}),
            "--ring: '1e9' is not a whole number (accepted: [1024, 524288])");
  EXPECT_EQ(nodeErrorFor({"--ring", "99999999999"}),
            "--ring: '99999999999' is outside the accepted range [1024, 524288]");
  EXPECT_EQ(nodeErrorFor({"--priority", "100"}),
            "--priority: '100' is outside the accepted range [1, 99]");
  EXPECT_EQ(nodeErrorFor({"--priority", "-5"}),
            "--priority: '-5' is not a whole number (accepted: [1, 99])");
  EXPECT_EQ(nodeErrorFor({"--hold", "-1"}),
            "--hold: -1 s is outside the accepted range [0, 86400] s");
  const std::string device = nodeErrorFor({"--device", std::string(1000, 'd') + "\x01"});
  EXPECT_NE(device.find("--device: 'ddd"), std::string::npos) << device;
  EXPECT_NE(device.find("... (1001 bytes)"), std::string::npos) << device;
  EXPECT_LT(device.size(), 200u) << device;
  EXPECT_EQ(nodeErrorFor(
                {"--rate", "1000", "--duration", "604800", "--ring", "1024", "--priority", "99"}),
            "");
}

TEST(OptionRanges, TheNodesSafetyAndSensorOptionsAreBounded) {
  // Huge values passed the node's own checks (positive and finite) and switched a guard off.
  EXPECT_EQ(nodeErrorFor({"--watchdog", "1e300"}),
            "--watchdog: 1e+300 s is outside the accepted range (0, 10] s");
  EXPECT_EQ(nodeErrorFor({"--connect-timeout", "1e9"}),
            "--connect-timeout: 1e+09 s is outside the accepted range (0, 3600] s");
  EXPECT_EQ(nodeErrorFor({"--max-step", "1e300"}),
            "--max-step: 1e+300 m is outside the accepted range (0, 1] m");
  EXPECT_EQ(nodeErrorFor({"--max-speed-rot", "inf"}),
            "--max-speed-rot: 'inf' is not a finite number (accepted: (0, 100] rad/s)");
  EXPECT_EQ(nodeErrorFor({"--max-hold", "1e6"}),
            "--max-hold: 1e+06 s is outside the accepted range [0, 60] s");
  EXPECT_EQ(nodeErrorFor({"--tare", "-1"}), "--tare: -1 s is outside the accepted range [0, 60] s");
  EXPECT_EQ(nodeErrorFor({"--reject-force", "1e300"}),
            "--reject-force: 1e+300 N is outside the accepted range (0, 1e+06] N");
  // The relations stay the library's, which names each parameter by the option typed (the
  // namer from the node's tables), with values as typed: no C++ field, no "1000.000000".
  EXPECT_EQ(nodeErrorFor({"--watchdog", "1e-4"}),
            "--watchdog 0.0001 s is shorter than one cycle (0.001 s at --rate 1000 Hz)");
  EXPECT_EQ(nodeErrorFor({"--saturate-force", "3000"}),
            "--reject-force 1000 N must be above --saturate-force 3000 N");
  EXPECT_EQ(nodeErrorFor({"--deadband-moment", "50"}),
            "--deadband-moment 50 N m must be below --saturate-moment 15 N m");
  EXPECT_EQ(nodeErrorFor({"--reconnect-timeout", "0.01"}),
            "--reconnect-timeout 0.01 s is shorter than --watchdog 0.02 s: the watchdog freezes "
            "first, a reconnection only after it");
}

TEST(OptionRanges, TheRobotDelayRangeIsTheRobotsOwnBound) {
  // One bound: what --robot-delay accepts, the simulated robot accepts, and no more.
  const app::OptionRange* delay = app::findOptionRange("robot-delay");
  ASSERT_NE(delay, nullptr);
  EXPECT_EQ(delay->max, kMaxTransportDelay_ms);
  HapticRobotParameters p;
  p.transport_delay_ms = delay->max;
  EXPECT_NO_THROW(p.validate());
  p.transport_delay_ms = std::nextafter(delay->max, 2 * delay->max);
  EXPECT_THROW(p.validate(), ParameterError);
}

TEST(OptionRanges, TheDefaultsAndValuesInRangeAreAccepted) {
  EXPECT_EQ(errorFor({}), "");
  EXPECT_EQ(errorFor({"--m-main", "12", "--scale", "0", "--d-joint", "0", "--seed", "4294967295",
                      "--release", "3", "--max-force", "1e6"}),
            "");
}

// A --config file read by parseAppOptions; returns the m-main it set or throws.
double mMainFromConfig(const std::string& config_path) {
  app::TwinOptions twin;
  po::options_description desc, model;
  app::addTwinOptions(model, desc, twin);
  const char* argv[] = {"test", "--config", config_path.c_str()};
  po::variables_map vm;
  std::ostringstream out;
  app::parseAppOptions(3, argv, desc, "config", "", "", "", vm, out);
  return twin.params.m_main_kg;
}

TEST(OptionRanges, ConfigFilesAreReadAsTextWithABomADirectoryIsNamed) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("haptictwin-config-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bom = (dir / "bom.ini").string(), nul = (dir / "nul.ini").string();
  std::ofstream(bom, std::ios::binary) << "\xEF\xBB\xBFm-main = 12\r\n";
  std::ofstream(nul, std::ios::binary) << std::string("m-main = 1\0\n", 12);
  EXPECT_EQ(mMainFromConfig(bom), 12.0);
  auto errorOf = [](const std::string& path) -> std::string {
    try {
      mMainFromConfig(path);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(
      errorOf(dir.string()),
      dir.string() + ": is a directory, not a file (expected a --config file (key = value lines))");
  EXPECT_EQ(errorOf(nul), nul + ":1: NUL byte at column 11: not a text file");
  EXPECT_EQ(errorOf((dir / "range.ini").string()),
            (dir / "range.ini").string() +
                ": no such file (expected a --config file (key = value lines))");
  fs::remove_all(dir);
}

// Issue 14 follow-up: the pose-jump bounds were computed from the struct's defaults, so
// --max-speed and --watchdog given on the command line did not change them. Unset (0) they are
// derived from the options as given.
TEST(OptionRanges, HapticNodeDerivedPoseJumpBoundsFollowMaxSpeedAndWatchdog) {
  auto parsed = [](const std::vector<std::string>& args) {
    const std::vector<const char*> argv = argvOf(args);
    app::NodeOptions o;
    std::ostringstream out;
    EXPECT_TRUE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
    return o.node.resolved();
  };
  const NodeParameters defaults = parsed({});
  const NodeParameters slower = parsed({"--max-speed", "0.5"});
  // min(max_step * rate, max_speed) * watchdog: the speed bound is the smaller one here.
  EXPECT_EQ(slower.max_pose_jump_m, 0.5 * defaults.watchdog_timeout_s);
  EXPECT_LT(slower.max_pose_jump_m, defaults.max_pose_jump_m);
  EXPECT_EQ(slower.max_pose_jump_rad, defaults.max_pose_jump_rad) << "the rotation's own limits";
  const NodeParameters longer = parsed({"--watchdog", "0.04"});
  EXPECT_EQ(longer.max_pose_jump_m, defaults.limits.max_speed_mps * 0.04);
  EXPECT_EQ(longer.max_pose_jump_rad, defaults.limits.max_speed_radps * 0.04);
  EXPECT_EQ(longer.reconnect_timeout_s, kReconnectWatchdogs * 0.04);
  // Given, they are kept; 0 says "derived".
  EXPECT_EQ(parsed({"--max-pose-jump", "0.05"}).max_pose_jump_m, 0.05);
  EXPECT_EQ(parsed({"--max-pose-jump", "0"}).max_pose_jump_m, defaults.max_pose_jump_m);
  EXPECT_EQ(parsed({"--reconnect-timeout", "2"}).reconnect_timeout_s, 2.0);
  EXPECT_EQ(parsed({"--max-tracking-lag", "0.1"}).getTrackingPathPoses(), 101u);
  // Refused naming the option: a lag longer than the path can hold, a reconnect before the freeze.
  std::string error = nodeErrorFor({"--max-tracking-lag", "3", "--rate", "2000"});  // 6001 poses
  EXPECT_NE(error.find("--max-tracking-lag"), std::string::npos) << error;
  error = nodeErrorFor({"--reconnect-timeout", "0.01"});
  EXPECT_NE(error.find("--reconnect-timeout"), std::string::npos) << error;
}

TEST(OptionRanges, TheReconnectTimeoutsHelpStatesTheDerivedValueFromItsConstant) {
  const std::vector<std::string> args = {"--help"};
  const std::vector<const char*> argv = argvOf(args);
  app::NodeOptions o;
  std::ostringstream out;
  EXPECT_FALSE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  // Boost wraps the help at any space: compare with the whitespace collapsed.
  std::string help;
  for (const char c : out.str()) {
    const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (!space || (!help.empty() && help.back() != ' ')) help += space ? ' ' : c;
  }
  const std::string derived = "0: " + shortestText(kReconnectWatchdogs) + " * watchdog";
  EXPECT_NE(help.find(derived), std::string::npos) << help;
}

TEST(OptionRanges, SensorReportsIsAppliedOrReactionOnTheNodeAndTheDeviceSim) {
  // The node: into its sensor parameters and the sidecar's settings; an unknown value refused.
  const std::vector<std::string> args = {"--sensor-reports", "reaction"};
  const std::vector<const char*> argv = argvOf(args);
  app::NodeOptions o;
  std::ostringstream out;
  ASSERT_TRUE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  EXPECT_EQ(o.node.sensor.reports, SensorReports::kReaction);
  EXPECT_EQ(o.settings["sensor-reports"], "reaction");
  EXPECT_EQ(app::NodeOptions{}.node.sensor.reports, SensorReports::kApplied);
  const std::string error = nodeErrorFor({"--sensor-reports", "Reaction"});
  EXPECT_EQ(error.rfind("--sensor-reports: 'Reaction' (known: applied", 0), 0u) << error;
  // The device sim registers the same entry (test_option_tables checks that it takes the key).
  struct Device {
    SensorReports reports = SensorReports::kApplied;
  } device;
  static const app::OptionTable<Device> table = {
      app::sensorReportsEntry<Device>(&Device::reports, "reports")};
  po::options_description desc;
  app::addOptions(desc, table, device);
  po::variables_map vm;
  po::store(po::parse_command_line(static_cast<int>(argv.size()), argv.data(), desc), vm);
  po::notify(vm);
  EXPECT_EQ(device.reports, SensorReports::kReaction);
}

}  // namespace
}  // namespace haptictwin
