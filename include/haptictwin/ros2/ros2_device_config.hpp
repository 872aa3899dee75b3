// What the ROS 2 haptic device (ros2_haptic_device.hpp) subscribes to and publishes, and how
// (docs/ros2.md). Topic names are ROS names ("/a/b"; on the wire "rt/a/b"). The defaults match a
// UR16e under ur_robot_driver with FZI's cartesian_motion_controller and the
// force_torque_sensor_broadcaster; haptictwin-node sets every field from its --ros2-* options.
#pragma once

#include <string>

#include "haptictwin/model/haptic_robot_spec.hpp"

namespace haptictwin {

/// Where the haptic robot's actual flange pose X_HF comes from.
enum class FlangePoseSource {
  kJointState,   ///< sensor_msgs/JointState of the haptic robot + its model's forward kinematics
  kPoseStamped,  ///< geometry_msgs/PoseStamped of the flange in the base frame
};
/// "joint-states" or "pose".
const char* toString(FlangePoseSource source);
/// The inverse of toString; throws std::invalid_argument naming the known words.
FlangePoseSource parseFlangePoseSource(const std::string& text);

/// The axes the wrench's components are expressed in (the reference point is always the flange F).
enum class WrenchAxes {
  kFlange,  ///< F's axes (a wrist sensor, as ur_robot_driver publishes it): rotated into H by R_HF
  kBase,    ///< H's axes: taken as they are
};
/// "flange" or "base".
const char* toString(WrenchAxes axes);
WrenchAxes parseWrenchAxes(const std::string& text);

/// DDS reliability of a subscription (the publications' are fixed: docs/ros2.md).
enum class Ros2Reliability {
  kBestEffort,  ///< matches best-effort (sensor data) and reliable publishers
  kReliable,    ///< matches reliable publishers only
};
/// "best-effort" or "reliable".
const char* toString(Ros2Reliability reliability);
Ros2Reliability parseRos2Reliability(const std::string& text);

struct Ros2DeviceConfig {
  /// DDS domain (0..232); -1: ROS_DOMAIN_ID from the environment, 0 when unset (as ROS 2 does).
  /// CYCLONEDDS_URI is read by Cyclone DDS itself, as under rmw_cyclonedds.
  int domain_id = -1;

  // --- Subscribed ---------------------------------------------------------------------------
  /// geometry_msgs/WrenchStamped from the force/torque sensor: the wrench at the flange F.
  std::string wrench_topic = "/force_torque_sensor_broadcaster/wrench";
  Ros2Reliability wrench_reliability = Ros2Reliability::kBestEffort;
  /// Every wrench's header.frame_id must be this; others are refused and counted. The check is
  /// of the name only: the frame it names must be the flange F (the wrench measured at F, in F's
  /// axes or H's: wrench_axes), as ur_robot_driver's `tool0` is; a sensor publishing at another
  /// point needs its wrench moved to F by its driver, not another name here.
  std::string sensor_frame = "tool0";
  WrenchAxes wrench_axes = WrenchAxes::kFlange;

  FlangePoseSource pose_source = FlangePoseSource::kJointState;
  /// sensor_msgs/JointState of the haptic robot (pose_source kJointState).
  std::string joint_state_topic = "/joint_states";
  /// geometry_msgs/PoseStamped of the flange in base_frame (pose_source kPoseStamped).
  std::string pose_topic = "/tcp_pose_broadcaster/pose";
  Ros2Reliability pose_reliability = Ros2Reliability::kBestEffort;
  /// The haptic robot's model for kJointState (the node sets it from its --haptic-robot
  /// options, the one model its reach check also uses).
  HapticRobotSpec robot;
  /// A wrench sample counts as fresh only while the newest pose sample is at most this old (s):
  /// a pose stream that stops freezes the twin (the node's watchdog), as a silent sensor does.
  double max_pose_age_s = 0.05;
  /// No wrench sample for this long (s, > 0, finite): the device reports no session
  /// (DeviceReading::session_id 0; valid stays true, as over UDP, so that the node sees the
  /// session change), so the node goes back to connecting and, after --connect-timeout, ends the
  /// run as a lost device, as over UDP; the next sample starts a new ramp and tare. The node sets
  /// it from --reconnect-timeout (NodeParameters::resolved()).
  double reconnect_timeout_s = 1.0;

  // --- Published ----------------------------------------------------------------------------
  /// The haptic robot's base frame H: frame_id of the target, and of every PoseStamped taken.
  /// "base": the built-in UR16e's base_link is UR's DH base, which ur_description names `base`
  /// (its `base_link` is yawed by pi), and ur_robot_driver's tcp_pose_broadcaster publishes in
  /// `base`: so H is one frame for the model's FK, the pose topic and the controller.
  std::string base_frame = "base";
  /// geometry_msgs/PoseStamped flange target X_HF*, reliable, every cycle.
  std::string target_topic = "/cartesian_motion_controller/target_frame";
  /// The twin for viewers: sensor_msgs/JointState, tf2_msgs/TFMessage on /tf, and its URDF as
  /// std_msgs/String (reliable, transient-local).
  std::string twin_joint_state_topic = "/haptictwin/joint_states";
  std::string tf_topic = "/tf";
  std::string description_topic = "/haptictwin/robot_description";
  /// Prefix of the twin's link frames on /tf, so that they never collide with the haptic robot's
  /// own (RViz2's RobotModel display: "TF Prefix").
  std::string tf_prefix = "haptictwin/";
  /// The twin's JointState and /tf at most this often (Hz); 0: every cycle.
  double viewer_rate_hz = 100.0;

  /// Throws std::invalid_argument naming the field (topic names as ROS 2 accepts them, frames
  /// non-empty, domain in range, rate finite and >= 0).
  void validate() const;
};

}  // namespace haptictwin
