// haptictwin-node's ROS 2 device options (option_tables_ros2.hpp): each --ros2-* option sets its
// Ros2DeviceConfig field, on the command line and in a config file; a bad value is refused
// naming the option; they are refused with another device, and --key-file with ros2. The
// sidecar's settings are the tables' read-back. The report's ROS 2 keys (node_report.hpp).
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <optional>
#include <sstream>

#include "app_test_support.hpp"
#include "haptictwin/errors.hpp"
#include "node_app.hpp"
#include "node_report.hpp"
#include "option_tables_ros2.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

using test::argvOf;
using test::nodeErrorFor;

app::NodeOptions parseNode(const std::vector<std::string>& args) {
  const std::vector<const char*> argv = argvOf(args);
  app::NodeOptions o;
  std::ostringstream out;
  EXPECT_TRUE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  return o;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// One value per option, none of them the default, and how to read the field it must set.
struct OptionCase {
  std::string key, value;
  std::function<bool(const Ros2DeviceConfig&)> holds;
};
std::vector<OptionCase> everyOption() {
  using C = Ros2DeviceConfig;
  return {
      {"ros2-domain", "42", [](const C& c) { return c.domain_id == 42; }},
      {"ros2-wrench-topic", "/ft/wrench",
       [](const C& c) { return c.wrench_topic == "/ft/wrench"; }},
      {"ros2-wrench-reliability", "reliable",
       [](const C& c) { return c.wrench_reliability == Ros2Reliability::kReliable; }},
      {"ros2-sensor-frame", "ft_frame", [](const C& c) { return c.sensor_frame == "ft_frame"; }},
      {"ros2-wrench-axes", "base", [](const C& c) { return c.wrench_axes == WrenchAxes::kBase; }},
      {"ros2-pose-source", "pose",
       [](const C& c) { return c.pose_source == FlangePoseSource::kPoseStamped; }},
      {"ros2-joint-state-topic", "/ur/joint_states",
       [](const C& c) { return c.joint_state_topic == "/ur/joint_states"; }},
      {"ros2-pose-topic", "/ur/pose", [](const C& c) { return c.pose_topic == "/ur/pose"; }},
      {"ros2-pose-reliability", "reliable",
       [](const C& c) { return c.pose_reliability == Ros2Reliability::kReliable; }},
      {"ros2-max-pose-age", "0.2", [](const C& c) { return c.max_pose_age_s == 0.2; }},
      {"ros2-base-frame", "world", [](const C& c) { return c.base_frame == "world"; }},
      {"ros2-target-topic", "/target", [](const C& c) { return c.target_topic == "/target"; }},
      {"ros2-twin-joint-state-topic", "/twin/joints",
       [](const C& c) { return c.twin_joint_state_topic == "/twin/joints"; }},
      {"ros2-tf-topic", "/tf_twin", [](const C& c) { return c.tf_topic == "/tf_twin"; }},
      {"ros2-description-topic", "/twin/description",
       [](const C& c) { return c.description_topic == "/twin/description"; }},
      {"ros2-tf-prefix", "twin/", [](const C& c) { return c.tf_prefix == "twin/"; }},
      {"ros2-viewer-rate", "30", [](const C& c) { return c.viewer_rate_hz == 30.0; }},
  };
}

TEST(Ros2Options, EachOptionSetsItsFieldOnTheCommandLineAndInAConfigFile) {
  const std::vector<OptionCase> cases = everyOption();
  // One case per entry of the table, each entry once.
  ASSERT_EQ(cases.size(), app::ros2DeviceTable().size());
  std::string ini = "device = ros2\n";
  for (const OptionCase& c : cases) {
    ASSERT_NE(app::findEntry(app::ros2DeviceTable(), c.key), nullptr) << c.key;
    EXPECT_FALSE(c.holds(Ros2DeviceConfig{})) << c.key << ": the case's value is the default";
    // With the pose source "pose": the joint-states source loads the haptic robot's model and
    // checks its links and base frame at the parse, which these values are not meant to satisfy.
    std::vector<std::string> args = {"--device", "ros2", "--" + c.key, c.value};
    if (c.key != "ros2-pose-source") args.insert(args.end(), {"--ros2-pose-source", "pose"});
    const app::NodeOptions o = parseNode(args);
    EXPECT_TRUE(c.holds(o.ros2)) << "--" << c.key << " " << c.value;
    ini += c.key + " = " + c.value + "\n";
  }
  // All of them at once from a config file (a valid combination: the pose source is "pose").
  const std::string path = test::writeTempFile("ros2-node.ini", ini);
  const app::NodeOptions o = parseNode({"--config", path});
  for (const OptionCase& c : cases) EXPECT_TRUE(c.holds(o.ros2)) << c.key << " from " << path;
}

TEST(Ros2Options, ABadValueIsRefusedNamingTheOption) {
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-max-pose-age", "soon"}),
            "--ros2-max-pose-age: 'soon' is not a finite number (accepted: (0, 10] s)");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-domain", "233"}),
            "--ros2-domain: '233' is outside the accepted range [0, 232]");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-domain", "-1"}).rfind("--ros2-domain: ", 0),
            0u);
  // Enums: the known words and the closest one.
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-pose-source", "joint-state"}),
            "--ros2-pose-source: 'joint-state' (known: joint-states, pose); did you mean "
            "'joint-states'?");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-wrench-reliability", "best_effort"}),
            "--ros2-wrench-reliability: 'best_effort' (known: best-effort, reliable); did you "
            "mean 'best-effort'?");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-wrench-axes", "flang"}),
            "--ros2-wrench-axes: 'flang' (known: flange, base); did you mean 'flange'?");
  // The numbers' ranges (option_ranges).
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-max-pose-age", "0"}),
            "--ros2-max-pose-age: 0 s is outside the accepted range (0, 10] s");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-viewer-rate", "-1"}),
            "--ros2-viewer-rate: -1 Hz is outside the accepted range [0, 10000] Hz");
  // validate()'s checks name the option, never the C++ field.
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"ros2-wrench-topic", "ft wrench"},
                                                        {"ros2-twin-joint-state-topic", "/a//b"},
                                                        {"ros2-tf-topic", "tf"},
                                                        {"ros2-sensor-frame", ""},
                                                        {"ros2-base-frame", ""}}) {
    const std::string error = nodeErrorFor({"--device", "ros2", "--" + key, value});
    EXPECT_EQ(error.rfind("--" + key + " ", 0), 0u) << error;
    EXPECT_FALSE(contains(error, "_topic") || contains(error, "_frame") || contains(error, "_s ") ||
                 contains(error, "_hz"))
        << error;
  }
  // The pi-yaw hazard is refused at the parse, naming the option (the device refuses it too).
  const std::string yaw = nodeErrorFor({"--device", "ros2", "--ros2-base-frame", "base_link"});
  EXPECT_EQ(
      yaw.rfind("--ros2-base-frame 'base_link' is not the base of the haptic robot's model", 0), 0u)
      << yaw;
  EXPECT_TRUE(contains(yaw, "set --ros2-base-frame to 'base'")) << yaw;
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-base-frame", "base_link",
                          "--ros2-pose-source", "pose"}),
            "");  // a PoseStamped names its own frame: checked per sample
  // A field named inside another's name is not renamed there.
  const std::string twin = nodeErrorFor({"--device", "ros2", "--ros2-twin-joint-state-topic", "x"});
  EXPECT_FALSE(contains(twin, "--ros2-joint-state-topic")) << twin;
}

// One model of the haptic robot: --haptic-robot and its links are the joint states' FK model and
// the reach check's; there is no second --ros2-robot-* set, and the device's refusals of the
// model name these options, never its C++ fields.
TEST(Ros2Options, TheHapticRobotOptionsAreTheJointStatesModel) {
  const app::NodeOptions o =
      parseNode({"--device", "ros2", "--haptic-robot", "ur16e", "--haptic-robot-base-link",
                 "base_link", "--haptic-robot-flange-link", "wrist_3_link", "--output", "x.csv"});
  EXPECT_EQ(o.ros2.robot.model, "ur16e");
  EXPECT_EQ(o.ros2.robot.base_link, "base_link");
  EXPECT_EQ(o.ros2.robot.flange_link, "wrist_3_link");
  // The retired options are refused, naming what replaced them.
  for (const auto& [gone, now] : std::vector<std::pair<std::string, std::string>>{
           {"ros2-robot-model", "haptic-robot"},
           {"ros2-robot-base-link", "haptic-robot-base-link"},
           {"ros2-robot-flange-link", "haptic-robot-flange-link"}}) {
    EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--" + gone, "ur16e"}),
              "unrecognised option '--" + gone + "'; --" + gone + " is now --" + now);
  }
  // A base link other than the DH base: its ROS frame is the link's own, so the default base
  // frame 'base' is refused, the fix naming the options.
  const std::string frame =
      nodeErrorFor({"--device", "ros2", "--haptic-robot-base-link", "shoulder_link"});
  EXPECT_TRUE(contains(frame,
                       "--ros2-base-frame 'base' is not the base of the haptic robot's "
                       "model 'ur16e'"))
      << frame;
  EXPECT_TRUE(contains(frame, "or --haptic-robot-base-link to the link --ros2-base-frame names"))
      << frame;
  EXPECT_FALSE(contains(frame, "robot.")) << frame;
  // The model that must exist is the joint states' one, refused at the parse.
  try {
    parseNode({"--device", "ros2", "--haptic-robot", "/nonexistent.urdf"});
    ADD_FAILURE() << "a missing model accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--haptic-robot: /nonexistent.urdf: no such file", 0), 0u)
        << e.what();
  }
  // A link the model lacks is the link option's fault.
  try {
    parseNode({"--device", "ros2", "--haptic-robot-flange-link", "nope"});
    ADD_FAILURE() << "a missing flange link accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--haptic-robot-flange-link 'nope': ", 0), 0u)
        << e.what();
  }
  // With the pose source there is no model, so the links alone are refused as doing nothing.
  EXPECT_TRUE(contains(nodeErrorFor({"--device", "ros2", "--ros2-pose-source", "pose",
                                     "--haptic-robot-base-link", "base_link"}),
                       "--haptic-robot-base-link without --haptic-robot"));
}

TEST(Ros2Options, TheyAreRefusedWithAnotherDeviceAndTheKeyFileWithRos2) {
  EXPECT_EQ(nodeErrorFor({"--device", "udp:127.0.0.1:47000", "--ros2-wrench-topic", "/ft"}),
            "--ros2-wrench-topic configures the ROS 2 device: give --device ros2, or leave it out "
            "(--device is 'udp:127.0.0.1:47000')");
  EXPECT_EQ(nodeErrorFor({"--ros2-viewer-rate", "10"}),
            "--ros2-viewer-rate configures the ROS 2 device: give --device ros2, or leave it out "
            "(--device is 'simulated')");
  // From a config file too; a default never counts as given.
  const std::string path = test::writeTempFile("ros2-udp.ini", "ros2-domain = 7\n");
  EXPECT_TRUE(contains(nodeErrorFor({"--config", path}), "--ros2-domain configures"));
  EXPECT_EQ(nodeErrorFor({"--device", "udp:127.0.0.1:47000"}), "");
  const std::string key = nodeErrorFor({"--device", "ros2", "--key-file", "link.key"});
  EXPECT_EQ(key.rfind("--key-file authenticates the UDP link, and DDS security is not", 0), 0u)
      << key;
  EXPECT_TRUE(
      contains(nodeErrorFor({"--device", "ros"}), "(known: simulated, udp:HOST:PORT, ros2)"));
}

// Sets an environment variable for the scope (restored after; no DDS here, the environment only).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* before = std::getenv(name)) before_ = before;
    if (value) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (before_) {
      ::setenv(name_, before_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> before_;
};

TEST(Ros2Options, ABadRosDomainIdIsRefusedAtTheParseUnlessTheOptionGivesTheDomain) {
  const ScopedEnv domain("ROS_DOMAIN_ID", "seven");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2"}),
            "ROS_DOMAIN_ID 'seven' is not a DDS domain: set it to an integer from 0 to 232 (the "
            "domain of the ROS 2 robot), or unset it for 0; or give --ros2-domain");
  EXPECT_EQ(nodeErrorFor({"--device", "ros2", "--ros2-domain", "7"}), "");
  EXPECT_EQ(nodeErrorFor({}), "");  // another device does not read it
}

TEST(Ros2Options, TheDeviceHelpNamesRos2AndTheOptionsHaveTheirGroup) {
  const std::vector<std::string> args = {"--help"};
  const std::vector<const char*> argv = argvOf(args);
  app::NodeOptions o;
  std::ostringstream out;
  EXPECT_FALSE(app::parseNodeOptions(static_cast<int>(argv.size()), argv.data(), o, out));
  const std::string help = out.str();
  const std::size_t group = help.find("ROS 2 device (--device ros2):");
  ASSERT_NE(group, std::string::npos) << help;
  for (const auto& e : app::ros2DeviceTable()) {
    EXPECT_GT(help.find("--" + e.key + " "), group) << e.key << " outside its group";
  }
  const app::OptionEntry<app::NodeOptions>* device =
      app::findEntry(app::nodeSessionTable(), "device");
  ASSERT_NE(device, nullptr);
  EXPECT_TRUE(contains(device->help, "udp:HOST:PORT")) << device->help;
  EXPECT_TRUE(contains(device->help, " or ros2 (")) << device->help;
}

TEST(Ros2Options, TheSettingsAreTheTablesReadBack) {
  const std::string ini = test::writeTempFile("settings.ini", "cutoff = 2e1\n");
  const app::NodeOptions o = parseNode(
      {"--device", "ros2", "--rate", "1e3", "--ros2-viewer-rate", "5e1", "--ros2-domain", "007",
       "--clamp-initial", "--realtime", "off", "--waypoint", "1,0,0,0,0,0,0", "--waypoint",
       "2,0.01,0,0,0,0,0", "--ros2-wrench-reliability", "reliable", "--config", ini});
  // Each as its table shows it: numbers in shortest form, counts in digits, flags as words.
  const std::map<std::string, std::string> expected = {
      {"device", "ros2"},
      {"rate", "1000"},
      {"ros2-viewer-rate", "50"},
      {"ros2-domain", "7"},
      {"clamp-initial", "true"},
      {"realtime", "false"},
      {"cutoff", "20"},
      {"waypoint", "1,0,0,0,0,0,0; 2,0.01,0,0,0,0,0"},
      {"ros2-wrench-reliability", "reliable"},
      {"config", ini},
  };
  for (const auto& [key, text] : expected) {
    ASSERT_EQ(o.settings.count(key), 1u) << key;
    EXPECT_EQ(o.settings.at(key), text) << key;
  }
  // Only what was given.
  EXPECT_EQ(o.settings.count("ros2-tf-prefix"), 0u);
  EXPECT_EQ(o.settings.count("duration"), 0u);
}

TEST(Ros2Options, TheNodeTableHasEveryOptionOfDescribeNode) {
  app::NodeOptions o;
  const boost::program_options::options_description desc = app::describeNode(o);
  EXPECT_EQ(desc.options().size(), app::nodeOptionTable().size());
  for (const auto& d : desc.options()) {
    EXPECT_NE(app::findEntry(app::nodeOptionTable(), d->long_name()), nullptr) << d->long_name();
  }
}

TEST(Ros2Options, TheDocsNameEveryOption) {
  const std::string doc = test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/docs/ros2.md");
  for (const auto& e : app::ros2DeviceTable()) {
    EXPECT_TRUE(contains(doc, "`--" + e.key + "`")) << "docs/ros2.md lacks --" << e.key;
  }
}

// --- The report --------------------------------------------------------------------------------

app::NodeReport reportWithLink() {
  app::NodeReport r;
  r.device = "ros2:7";
  r.link.received = 11;
  r.link.rejected = 9;
  r.link.sent = 13;
  r.link.send_errors = 5;
  r.link.poses_received = 17;
  r.link.wrong_frame = 2;
  r.link.missing_joints = 3;
  r.link.non_finite = 4;
  r.link.multiple_publishers = 6;
  r.link.viewer_published = 19;
  return r;
}

TEST(Ros2Report, TheRos2DeviceAddsItsCountersDomainAndUri) {
  app::NodeReport r = reportWithLink();
  r.ros2 = app::Ros2Report{7, std::string("file:///etc/cyclone.xml")};
  const Json j = r.toJson();
  const Json& link = j.at("link");
  EXPECT_EQ(link.at("received"), 11u);
  EXPECT_EQ(link.at("rejected"), 9u);
  EXPECT_EQ(link.at("sent"), 13u);
  EXPECT_EQ(link.at("poses_received"), 17u);
  EXPECT_EQ(link.at("wrong_frame"), 2u);
  EXPECT_EQ(link.at("missing_joints"), 3u);
  EXPECT_EQ(link.at("non_finite"), 4u);
  EXPECT_EQ(link.at("multiple_publishers"), 6u);
  EXPECT_EQ(link.at("viewer_published"), 19u);
  // The totals agree: every rejected sample is in rejected_total.
  EXPECT_EQ(link.at("rejected_total"), 9u);
  // No UDP-only key: a zero there would read as measured over DDS.
  for (const char* key :
       {"duplicates", "stale", "lost", "foreign", "sessions_started", "sessions_ended", "hellos",
        "hello_send_errors", "reconnects", "drain_limited", "kernel_drops", "receive_buffer_bytes",
        "drain_bound", "rejected_by_reason", "rejects", "refusals"}) {
    EXPECT_FALSE(link.contains(key)) << key;
  }
  EXPECT_EQ(j.at("ros2").at("domain_id"), 7);
  EXPECT_EQ(j.at("ros2").at("cyclonedds_uri"), "file:///etc/cyclone.xml");
  r.ros2->cyclonedds_uri.reset();
  EXPECT_TRUE(r.toJson().at("ros2").at("cyclonedds_uri").is_null());
  std::ostringstream text;
  r.printText(text);
  EXPECT_TRUE(
      contains(text.str(),
               "  link: ROS 2 domain 7 (CYCLONEDDS_URI unset): 11 wrench samples, 17 poses "
               "received, 13 targets sent (5 not sent), 19 viewer messages published\n"
               "  rejected: 9 (2 wrong frame_id, 3 missing joints, 4 not finite, 6 while several "
               "wrench publishers matched)\n"))
      << text.str();
}

TEST(Ros2Report, AnotherDeviceHasNoRos2Keys) {
  const app::NodeReport r = reportWithLink();
  const Json j = r.toJson();
  EXPECT_FALSE(j.contains("ros2"));
  for (const char* key : {"poses_received", "wrong_frame", "missing_joints", "non_finite",
                          "multiple_publishers", "viewer_published"}) {
    EXPECT_FALSE(j.at("link").contains(key)) << key;
  }
  for (const char* key : {"hellos", "sessions_started", "kernel_drops", "rejects", "refusals"}) {
    EXPECT_TRUE(j.at("link").contains(key)) << key;
  }
  std::ostringstream text;
  r.printText(text);
  EXPECT_TRUE(contains(text.str(), "  link: 11 samples, 0 lost, 13 setpoints sent; "))
      << text.str();
  EXPECT_FALSE(contains(text.str(), "ROS 2")) << text.str();
}

// The connect-timeout message says what the node counted when samples came but it never
// started, for every device.
TEST(NodeReport, AConnectTimeoutNamesWhatKeptTheNodeFromStarting) {
  NodeCounters c;
  EXPECT_EQ(app::describeStartFailures(c), "");
  c.connect_cycles = 5000;  // waiting alone is not a failure to start
  EXPECT_EQ(app::describeStartFailures(c), "");
  c.pose_jumps = 12;
  c.startup_restarts = 3;
  const std::string m = app::describeStartFailures(c);
  EXPECT_EQ(m.rfind(" after 12 pose jumps, 3 start-up restarts (pose jumps: the haptic robot does "
                    "not follow the flange targets",
                    0),
            0u)
      << m;
  EXPECT_TRUE(contains(m, "; start-up restarts: the samples went stale")) << m;
  c = NodeCounters{};
  c.device_restarts = 2;
  EXPECT_EQ(app::describeStartFailures(c), " after 2 device restarts");
}

// The domain is the device's (Ros2HapticDevice::getDomainId), not resolved again from
// ROS_DOMAIN_ID; CYCLONEDDS_URI is read from the environment.
TEST(Ros2Report, TheDomainIsTheDevicesAndTheUriComesFromTheEnvironment) {
  {
    const ScopedEnv domain("ROS_DOMAIN_ID", "23"), uri("CYCLONEDDS_URI", nullptr);
    EXPECT_EQ(app::makeRos2Report(5).domain_id, 5);
    EXPECT_EQ(app::makeRos2Report(0).domain_id, 0);
    EXPECT_FALSE(app::makeRos2Report(5).cyclonedds_uri.has_value());
  }
  const ScopedEnv domain("ROS_DOMAIN_ID", nullptr), uri("CYCLONEDDS_URI", "<CycloneDDS/>");
  EXPECT_EQ(app::makeRos2Report(0).cyclonedds_uri.value_or(""), "<CycloneDDS/>");
}

}  // namespace
}  // namespace haptictwin
