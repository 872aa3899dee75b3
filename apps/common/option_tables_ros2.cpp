#include "option_tables_ros2.hpp"

#include <cctype>
#include <initializer_list>

#include "haptictwin/model/haptic_robot_model.hpp"
#include "haptictwin/ros2/haptic_robot_kinematics.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "option_tables_fit.hpp"

namespace haptictwin::app {

namespace {

using C = Ros2DeviceConfig;

constexpr std::initializer_list<Ros2Reliability> kReliabilities = {Ros2Reliability::kBestEffort,
                                                                   Ros2Reliability::kReliable};

bool isNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// Every whole-word `field` in `message` replaced by `option`.
void replaceField(std::string& message, const std::string& field, const std::string& option) {
  for (std::size_t at = message.find(field); at != std::string::npos;
       at = message.find(field, at)) {
    const std::size_t end = at + field.size();
    const bool whole = (at == 0 || !isNameChar(message[at - 1])) &&
                       (end == message.size() || !isNameChar(message[end]));
    if (whole) {
      message.replace(at, field.size(), option);
      at += option.size();
    } else {
      at = end;
    }
  }
}

}  // namespace

const OptionTable<C>& ros2DeviceTable() {
  static const OptionTable<C> table = {
      ros2DomainEntry<C>(HT_MEMBER(C, domain_id)),
      textEntry<C>("ros2-wrench-topic", HT_MEMBER(C, wrench_topic),
                   "subscribed: geometry_msgs/WrenchStamped of the force/torque sensor, the wrench "
                   "at the flange F (N, N m; a ROS name, on the wire rt/<name>)"),
      enumValueEntry("ros2-wrench-reliability", HT_MEMBER(C, wrench_reliability),
                     "QoS of the wrench's subscription: best-effort matches best-effort (sensor "
                     "data) and reliable publishers, reliable only reliable ones",
                     kReliabilities, parseRos2Reliability),
      textEntry<C>("ros2-sensor-frame", HT_MEMBER(C, sensor_frame),
                   "every wrench's header.frame_id must be this; others are refused and counted "
                   "(wrong_frame)"),
      enumValueEntry("ros2-wrench-axes", HT_MEMBER(C, wrench_axes),
                     "the axes the wrench is expressed in (its point is the flange F): flange "
                     "(F's axes, a wrist sensor: rotated into H) or base (H's axes)",
                     {WrenchAxes::kFlange, WrenchAxes::kBase}, parseWrenchAxes),
      enumValueEntry("ros2-pose-source", HT_MEMBER(C, pose_source),
                     "where the actual flange pose X_HF comes from: joint-states (the haptic "
                     "robot's sensor_msgs/JointState and its model's forward kinematics) or pose "
                     "(a geometry_msgs/PoseStamped of the flange in --ros2-base-frame)",
                     {FlangePoseSource::kJointState, FlangePoseSource::kPoseStamped},
                     parseFlangePoseSource),
      textEntry<C>("ros2-joint-state-topic", HT_MEMBER(C, joint_state_topic),
                   "subscribed (--ros2-pose-source joint-states): sensor_msgs/JointState of the "
                   "haptic robot (rad or m)"),
      textEntry<C>("ros2-pose-topic", HT_MEMBER(C, pose_topic),
                   "subscribed (--ros2-pose-source pose): geometry_msgs/PoseStamped of the flange "
                   "F in --ros2-base-frame (m)"),
      enumValueEntry("ros2-pose-reliability", HT_MEMBER(C, pose_reliability),
                     "QoS of the pose's subscription (JointState or PoseStamped), as "
                     "--ros2-wrench-reliability",
                     kReliabilities, parseRos2Reliability),
      numberEntry<C>("ros2-max-pose-age", HT_MEMBER(C, max_pose_age_s), "s",
                     "a wrench sample counts as fresh only while the newest pose sample is at "
                     "most this old: a pose stream that stops freezes the twin"),
      textEntry<C>("ros2-base-frame", HT_MEMBER(C, base_frame),
                   "the haptic robot's base frame H: frame_id of the target and of every "
                   "PoseStamped taken"),
      textEntry<C>("ros2-target-topic", HT_MEMBER(C, target_topic),
                   "published: geometry_msgs/PoseStamped flange target X_HF* in "
                   "--ros2-base-frame (m), reliable, every cycle"),
      textEntry<C>("ros2-twin-joint-state-topic", HT_MEMBER(C, twin_joint_state_topic),
                   "published: sensor_msgs/JointState of the twin, for viewers (rad or m)"),
      textEntry<C>("ros2-tf-topic", HT_MEMBER(C, tf_topic),
                   "published: tf2_msgs/TFMessage of the twin's links, placed in "
                   "--ros2-base-frame through --X_HR (m)"),
      textEntry<C>("ros2-description-topic", HT_MEMBER(C, description_topic),
                   "published: std_msgs/String, the twin's URDF (reliable, transient-local, as "
                   "robot_state_publisher does)"),
      textEntry<C>("ros2-tf-prefix", HT_MEMBER(C, tf_prefix),
                   "prefix of the twin's link frames on /tf, apart from the haptic robot's own "
                   "(RViz2's RobotModel display: TF Prefix)"),
      numberEntry<C>("ros2-viewer-rate", HT_MEMBER(C, viewer_rate_hz), "Hz",
                     "the twin's JointState and /tf at most this often; 0: every cycle"),
  };
  return table;
}

std::string nameRos2Options(std::string message) {
  for (const OptionEntry<C>& entry : ros2DeviceTable()) {
    replaceField(message, entry.member, "--" + entry.key);
  }
  // The haptic robot's model (Ros2DeviceConfig::robot) is the node's --haptic-robot options.
  for (const OptionEntry<HapticRobotSpec>& entry : hapticRobotSpecTable()) {
    replaceField(message, "robot." + entry.member, "--" + entry.key);
  }
  return message;
}

void validateRos2Options(const Ros2DeviceConfig& config) {
  try {
    config.validate();
    if (config.pose_source == FlangePoseSource::kJointState) {
      checkBaseFrame(config, loadHapticRobotOption(config.robot));  // here, before any file
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(nameRos2Options(e.what()));
  }
}

}  // namespace haptictwin::app
