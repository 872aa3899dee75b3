// The limits a program is checked against (joint_limits.hpp): a ROS joint_limits YAML (MoveIt's
// joint_limits.yaml, ros2_control's form), the URDF's <limit velocity>, the --max-velocity
// fallback, the scales, and every bad file named with its line.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "haptictwin/program/joint_limits.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

#define EXPECT_HAS(text, part)                               \
  EXPECT_NE(std::string(text).find(part), std::string::npos) \
      << "no '" << (part) << "' in: " << (text)

// arm_j1 revolute at 2 rad/s, arm_j2 revolute without a velocity limit (velocity="0"), arm_j3
// prismatic at 0.5 m/s; a gripper joint beyond the tip.
const char* kUrdf = R"(<robot name="arm">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="finger"/>
  <joint name="arm_j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
  <joint name="arm_j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="0" effort="1"/></joint>
  <joint name="arm_j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.4" velocity="0.5" effort="1"/></joint>
  <joint name="gripper" type="prismatic"><parent link="l3"/><child link="finger"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="1"/></joint>
</robot>)";

RobotModel arm(double scale = 1.0) {
  ChainSpec spec;
  spec.tip_link = "l3";
  spec.scale = scale;
  return loadRobotModelFromString(kUrdf, "arm.urdf", spec);
}

std::string yamlFile(const std::string& text) {
  static int n = 0;
  return test::writeTempFile("limits" + std::to_string(n++) + ".yaml", text);
}

std::string errorOfYaml(const std::string& text) {
  try {
    readJointLimitsYaml(yamlFile(text));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

// MoveIt Setup Assistant's form: scaling factors at the top, has_* false with max_* 0.
const char* kMoveIt = R"(default_velocity_scaling_factor: 0.1
default_acceleration_scaling_factor: 0.1
joint_limits:
  arm_j1:
    has_velocity_limits: true
    max_velocity: 1.5
    has_acceleration_limits: true
    max_acceleration: 4
  arm_j2:
    has_velocity_limits: true
    max_velocity: 3
    has_acceleration_limits: false
    max_acceleration: 0
  arm_j3:
    has_velocity_limits: false
    max_velocity: 0
    has_acceleration_limits: true
    max_acceleration: 2.0
  gripper:
    has_velocity_limits: true
    max_velocity: 0.1
)";

TEST(JointLimitsYaml, MoveItsFileIsRead) {
  const JointLimitsYaml y = readJointLimitsYaml(yamlFile(kMoveIt));
  ASSERT_EQ(y.joints.size(), 4u);
  EXPECT_EQ(y.joints.at("arm_j1").max_velocity, 1.5);
  EXPECT_EQ(y.joints.at("arm_j1").max_acceleration, 4.0);
  EXPECT_EQ(y.joints.at("arm_j1").line, 4u);
  EXPECT_EQ(y.joints.at("arm_j2").max_velocity, 3.0);
  EXPECT_FALSE(y.joints.at("arm_j2").max_acceleration);
  EXPECT_FALSE(y.joints.at("arm_j3").max_velocity);
  EXPECT_EQ(y.joints.at("arm_j3").max_acceleration, 2.0);
  EXPECT_EQ(y.joints.at("gripper").line, 19u);
}

TEST(JointLimitsYaml, Ros2ControlsRobotDescriptionPlanningFormIsRead) {
  const JointLimitsYaml y = readJointLimitsYaml(yamlFile(
      "robot_description_planning:\n  joint_limits:\n    arm_j1:\n      has_velocity_limits: "
      "true\n      max_velocity: 0.7\n      has_position_limits: true\n      min_position: -1\n"
      "      max_position: 1\n      has_effort_limits: true\n      max_effort: 10\n"));
  EXPECT_EQ(y.joints.at("arm_j1").max_velocity, 0.7);
  EXPECT_EQ(y.joints.at("arm_j1").line, 3u);
}

TEST(JointLimitsYaml, EveryBadFileIsNamedWithItsLine) {
  const std::string unknown =
      errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    max_velocty: 1\n");
  EXPECT_HAS(unknown, ":4: joint 'arm_j1', unknown key 'max_velocty'");
  EXPECT_HAS(unknown, "did you mean 'max_velocity'");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n"),
             ":2: joint 'arm_j1', has_velocity_limits: true without max_velocity");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    "
                         "max_velocity: -2\n"),
             ":4: joint 'arm_j1', max_velocity: -2 is not > 0");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    "
                         "max_velocity: 0\n"),
             "max_velocity: 0 is not > 0");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_acceleration_limits: true\n    "
                         "max_acceleration: fast\n"),
             ":4: joint 'arm_j1', max_acceleration: 'fast' is not a finite number");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    "
                         "max_velocity: .inf\n"),
             "max_velocity: '.inf' is not a finite number");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: maybe\n"),
             ":3: joint 'arm_j1', has_velocity_limits: 'maybe' is not true or false");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    max_velocity: 1\n"),
             ":3: joint 'arm_j1': max_velocity without has_velocity_limits: true");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1: [1, 2\n"), ":3: YAML syntax error");
  EXPECT_HAS(errorOfYaml("joint_limts:\n  arm_j1: {}\n"),
             "no map 'joint_limits:' ('joint_limts'?)");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1: 3\n"), ":2: joint 'arm_j1': expected a map");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1: {}\n  arm_j1: {}\n"),
             ":3: joint 'arm_j1' again (first on line 2)");
  EXPECT_HAS(errorOfYaml(""), ":1: no map 'joint_limits:'");
}

TEST(ProgramLimits, YamlOverridesTheUrdfAndTheFallbackServesOnlyAJointWithout) {
  const RobotModel model = arm();
  ProgramLimitOptions o;
  o.max_velocity = 0.25;
  std::vector<ProgramJointLimit> l = resolveProgramLimits(model, o);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].max_velocity, 2.0);  // the URDF's, not the fallback
  EXPECT_EQ(l[0].velocity_source, "URDF");
  EXPECT_EQ(l[1].max_velocity, 0.25);  // velocity="0": the fallback
  EXPECT_EQ(l[1].velocity_source, "--max-velocity");
  EXPECT_EQ(l[2].max_velocity, 0.5);
  EXPECT_EQ(l[0].max_acceleration, 0.0);

  o.joint_limits_yaml = yamlFile(kMoveIt);
  std::vector<std::string> ignored;
  l = resolveProgramLimits(model, o, &ignored);
  EXPECT_EQ(l[0].max_velocity, 1.5);  // the YAML's replaces the URDF's
  EXPECT_EQ(l[0].velocity_source, o.joint_limits_yaml + ":4");
  EXPECT_EQ(l[0].max_acceleration, 4.0);
  EXPECT_EQ(l[0].acceleration_source, o.joint_limits_yaml + ":4");
  EXPECT_EQ(l[1].max_velocity, 3.0);
  EXPECT_EQ(l[2].max_velocity, 0.5);  // has_velocity_limits: false: the URDF's
  EXPECT_EQ(l[2].max_acceleration, 2.0);
  EXPECT_EQ(ignored, std::vector<std::string>{"gripper"});  // beyond the tip: reported

  o.velocity_scale = 0.5;
  o.acceleration_scale = 0.25;
  l = resolveProgramLimits(model, o);
  EXPECT_EQ(l[0].max_velocity, 0.75);
  EXPECT_EQ(l[0].max_acceleration, 1.0);
}

TEST(ProgramLimits, AJointWithoutAnyVelocityLimitIsNamedWithBothFixes) {
  try {
    resolveProgramLimits(arm(), {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_HAS(e.what(), "arm.urdf: joint 'arm_j2' has no velocity limit");
    EXPECT_HAS(e.what(), "add <limit velocity=");
    EXPECT_HAS(e.what(), "--max-velocity");
  }
}

TEST(ProgramLimits, PrismaticLimitsScaleWithTheModel) {
  const RobotModel model = arm(0.5);
  ProgramLimitOptions o;
  o.max_velocity = 1.0;
  o.joint_limits_yaml = yamlFile(kMoveIt);
  const std::vector<ProgramJointLimit> l = resolveProgramLimits(model, o);
  EXPECT_EQ(l[0].max_velocity, 1.5);      // revolute: not scaled
  EXPECT_EQ(l[2].max_velocity, 0.25);     // URDF 0.5 m/s, scaled by the loader
  EXPECT_EQ(l[2].max_acceleration, 1.0);  // YAML 2 m/s^2 x 0.5
  o.joint_limits_yaml = yamlFile(
      "joint_limits:\n  arm_j3:\n    has_velocity_limits: true\n"
      "    max_velocity: 0.3\n");
  EXPECT_EQ(resolveProgramLimits(model, o)[2].max_velocity, 0.15);
}

TEST(ProgramLimits, AYamlJointCloseToAChainJointIsRefusedAndBadScalesToo) {
  ProgramLimitOptions o;
  o.max_velocity = 1.0;
  o.joint_limits_yaml = yamlFile(
      "joint_limits:\n  arm_j4:\n    has_velocity_limits: true\n"
      "    max_velocity: 0.3\n");
  try {
    resolveProgramLimits(arm(), o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_HAS(e.what(), ":2: joint 'arm_j4' is not a joint of the chain of arm.urdf");
    EXPECT_HAS(e.what(), "did you mean");
  }
  ProgramLimitOptions s;
  s.max_velocity = 1.0;
  for (double bad : {0.0, 1.5, -1.0}) {
    s.velocity_scale = bad;
    EXPECT_THROW(resolveProgramLimits(arm(), s), std::invalid_argument) << bad;
  }
}

// ur_description's config/ur16e/joint_limits.yaml's form: every value `!degrees` (xacro's
// load_yaml converts them to radians).
std::string urJointLimits() {
  std::string y = "joint_limits:\n";
  const char* joints[] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  const char* speed[] = {"120.0", "120.0", "180.0", "180.0", "180.0", "180.0"};
  const char* range[] = {"360.0", "360.0", "180.0", "360.0", "360.0", "360.0"};
  for (int i = 0; i < 6; ++i) {
    y += std::string("  ") + joints[i] +
         ":\n"
         "    # acceleration limits are not publicly available\n"
         "    has_acceleration_limits: false\n"
         "    has_effort_limits: true\n"
         "    has_position_limits: true\n"
         "    has_velocity_limits: true\n"
         "    max_effort: 150.0\n"
         "    max_position: !degrees  " +
         range[i] + "\n    max_velocity: !degrees  " + speed[i] + "\n    min_position: !degrees -" +
         range[i] + "\n";
  }
  return y;
}

TEST(JointLimitsYaml, UrsDegreesTagIsConvertedToRadians) {
  const RobotModel ur = loadBuiltinModel("ur16e");
  ProgramLimitOptions o;
  o.joint_limits_yaml = yamlFile(urJointLimits());
  const std::vector<ProgramJointLimit> l = resolveProgramLimits(ur, o);
  ASSERT_EQ(l.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const double degrees = i < 2 ? 120.0 : 180.0;
    // x pi/180 as the reader computes it: exact. Untagged, it would be 120 or 180 (rad/s).
    EXPECT_EQ(l[i].max_velocity, degrees * (M_PI / 180.0)) << l[i].joint;
    // Below the URDF's rounded 2.0944 / 3.1416 rad/s: the YAML's is used.
    EXPECT_EQ(l[i].velocity_source, o.joint_limits_yaml + ":" + std::to_string(2 + 10 * i))
        << l[i].joint;
    EXPECT_EQ(l[i].note, "");
  }
  // !radians, !!float and !!int are taken as written.
  const JointLimitsYaml y = readJointLimitsYaml(yamlFile(
      "joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    max_velocity: !radians 1.25\n"
      "    has_acceleration_limits: !!bool true\n    max_acceleration: !!int 3\n"
      "  arm_j3:\n    has_velocity_limits: true\n    max_velocity: !!float 0.5\n"));
  EXPECT_EQ(y.joints.at("arm_j1").max_velocity, 1.25);
  EXPECT_EQ(y.joints.at("arm_j1").max_acceleration, 3.0);
  EXPECT_EQ(y.joints.at("arm_j3").max_velocity, 0.5);
}

TEST(JointLimitsYaml, OtherTagsQuotedNumbersAndDegreesOnAPrismaticJointAreRefused) {
  const std::string head = "joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n";
  EXPECT_HAS(errorOfYaml(head + "    max_velocity: !grad 100\n"),
             ":4: joint 'arm_j1', max_velocity: tag '!grad' is not understood");
  EXPECT_HAS(errorOfYaml(head + "    max_velocity: !!bool 1\n"), "tag '!!bool'");
  EXPECT_HAS(errorOfYaml(head + "    max_velocity: \"1.5\"\n"),
             ":4: joint 'arm_j1', max_velocity: '1.5' is a string");
  EXPECT_HAS(errorOfYaml(head + "    max_velocity: !!str 1.0\n"),
             ":4: joint 'arm_j1', max_velocity: '1.0' is a string");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: \"true\"\n"),
             ":3: joint 'arm_j1', has_velocity_limits: 'true' is quoted, not true or false");
  ProgramLimitOptions o;
  o.max_velocity = 1.0;
  o.joint_limits_yaml = yamlFile(
      "joint_limits:\n  arm_j3:\n    has_velocity_limits: true\n"
      "    max_velocity: !degrees 10\n");
  try {
    resolveProgramLimits(arm(), o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_HAS(e.what(), ":4: joint 'arm_j3', max_velocity: !degrees on a prismatic joint");
  }
}

TEST(ProgramLimits, AYamlLimitAboveTheUrdfsIsNotUsedAndTheNoteSaysSo) {
  ProgramLimitOptions o;
  o.max_velocity = 1.0;
  o.joint_limits_yaml = yamlFile(
      "joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    max_velocity: 3.5\n"
      "  arm_j3:\n    has_velocity_limits: true\n    max_velocity: 0.3\n");
  const std::vector<ProgramJointLimit> l = resolveProgramLimits(arm(), o);
  EXPECT_EQ(l[0].max_velocity, 2.0);  // the URDF's rating, not the YAML's 3.5
  EXPECT_EQ(l[0].velocity_source, "URDF");
  EXPECT_EQ(l[0].note, "the YAML's 3.5 rad/s (" + o.joint_limits_yaml +
                           ":4) is above the URDF's 2 rad/s: the URDF's is used");
  EXPECT_EQ(l[2].max_velocity, 0.3);  // lower than the URDF's 0.5: replaces it
  EXPECT_EQ(l[2].velocity_source, o.joint_limits_yaml + ":5");
  EXPECT_EQ(l[2].note, "");
}

TEST(ProgramLimits, AYamlWithNoJointOfTheChainIsTheWrongRobotsFile) {
  ProgramLimitOptions o;
  o.max_velocity = 1.0;
  o.joint_limits_yaml = yamlFile(urJointLimits());
  try {
    resolveProgramLimits(arm(), o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_HAS(e.what(), o.joint_limits_yaml +
                             ": none of its joints ('elbow_joint', "
                             "'shoulder_lift_joint', 'shoulder_pan_joint', "
                             "'wrist_1_joint', ... (6))");
    EXPECT_HAS(e.what(), "is in the chain of arm.urdf ('arm_j1', 'arm_j2', 'arm_j3')");
    EXPECT_HAS(e.what(), "is this the file for 'arm'?");
  }
}

TEST(JointLimitsYaml, RepeatedKeysAreRefusedWithBothLinesAndSoftLimitsAccepted) {
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n"
                         "    max_velocity: 1\n    max_velocity: 5\n"),
             ":5: joint 'arm_j1': key 'max_velocity' again (first on line 4)");
  EXPECT_HAS(errorOfYaml("joint_limits:\n  arm_j1: {}\njoint_limits:\n  arm_j2: {}\n"),
             ":3: top-level key 'joint_limits' again (first on line 1)");
  const JointLimitsYaml y = readJointLimitsYaml(
      yamlFile("joint_limits:\n  arm_j1:\n    has_velocity_limits: true\n    max_velocity: 1\n"
               "    has_soft_limits: true\n    k_position: 100.0\n    k_velocity: 20.0\n"
               "    soft_lower_limit: -0.9\n    soft_upper_limit: 0.9\n"));
  EXPECT_EQ(y.joints.at("arm_j1").max_velocity, 1.0);
}

}  // namespace
}  // namespace haptictwin
