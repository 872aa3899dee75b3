// haptictwin-ros2-peer's options: the ROS 2 side of a UR16e set-up for the tests (its topics,
// QoS and frames as ur_robot_driver, the force_torque_sensor_broadcaster and cartesian_controllers
// have them), the simulated robot and hand from the apps' shared tables, the test scenarios
// (silent sensor, wrong frame_id) and the twin it checks on the viewer topics.
#pragma once

#include <ostream>
#include <string>

#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/wrench_sign.hpp"
#include "simulation_options.hpp"

namespace haptictwin::peer {

struct PeerOptions {
  // --- The ROS 2 side (names are ROS names; on the wire "rt" + name) ---------------------------
  std::string wrench_topic = "/force_torque_sensor_broadcaster/wrench";
  std::string wrench_reliability = "best-effort";  ///< "best-effort" or "reliable"
  std::string sensor_frame = "tool0";              ///< the wrench's header.frame_id
  std::string pose_source = "joint-states";        ///< "joint-states" or "pose"
  std::string joint_state_topic = "/joint_states";
  std::string pose_topic = "/tcp_pose_broadcaster/pose";
  std::string base_frame =
      "base";  ///< H (ur_description's base): the pose's frame_id, the target's expected one
  std::string target_topic = "/cartesian_motion_controller/target_frame";
  std::string twin_joint_state_topic = "/haptictwin/joint_states";
  std::string tf_topic = "/tf";
  std::string description_topic = "/haptictwin/robot_description";
  std::string tf_prefix = "haptictwin/";

  // --- The twin the viewer topics must show ------------------------------------------------
  std::string twin_model = "panda";  ///< a built-in model's name (the node's --model)
  /// X_HR as the node's --X_HR: x,y,z (m), roll,pitch,yaw (rad).
  std::string X_HR = "0,0,0,0,0,0";
  bool expect_twin = true;  ///< a viewer check never exercised fails too

  // --- The station -------------------------------------------------------------------------
  double rate_hz = 1000.0;         ///< robot steps per second (Hz)
  double publish_rate_hz = 500.0;  ///< wrench and pose samples per second (Hz), divides rate
  /// The flange's pose in H at start: x,y,z (m), roll,pitch,yaw (rad) (haptictwin-device-sim's).
  std::string start_pose = "0.33,0.02,0.5,3.141592653589793,0,0";
  double setpoint_timeout_s = 0.05;  ///< no target for this long: the robot holds still (s)
  /// The operator grips once the target has stayed within 1 um and 1 urad for this long (s):
  /// ROS 2 carries no node state, so the ramp's end and the tare (the target held) are what a
  /// person at the robot would wait for (docs/ros2.md).
  double grip_after_still_s = 1.0;
  HapticRobotParameters robot;
  OperatorParameters hand;
  app::HandMotionOptions motion;
  SensorReports sensor_reports = SensorReports::kApplied;

  // --- Test scenarios (times after the grip, s) ---------------------------------------------
  double silent_at_s = -1.0, silent_for_s = 0.0;  ///< no wrench published in [at, at + for)
  double wrong_frame_at_s = -1.0;                 ///< < 0: never
  unsigned wrong_frame_count = 0;                 ///< wrench samples with a wrong frame_id
  std::string wrong_frame_id = "wrong_sensor_frame";
  /// Added along the flange's z to the wrong-frame samples (N), so that one taken would show.
  double wrong_frame_force_N = 500.0;

  // --- The run -------------------------------------------------------------------------------
  double duration_s = 60.0;  ///< stop after this long at most (s)
  /// Once targets came, none for this long ends the run (s; 0: never): the node has stopped.
  double exit_after_silence_s = 1.0;
  std::string report;  ///< the JSON report's path ("" : none)
};

/// Parses argv; false when --help was printed to `out`. Throws app::CommandLineError.
bool parsePeerOptions(int argc, const char* const* argv, PeerOptions& o, std::ostream& out);

}  // namespace haptictwin::peer
