// A program as trajectory_msgs/msg/JointTrajectory in YAML (yaml-cpp's emitter): the message that
// `ros2 topic pub --once <topic> trajectory_msgs/msg/JointTrajectory "$(cat prog.yaml)"` sends,
// and the control_msgs/action/FollowJointTrajectory goal (`trajectory:` holding the same) that
// `ros2 action send_goal` sends. Position-only points (so the controller interpolates linearly:
// the path is the program's), header.stamp 0 (start on arrival), times as {sec, nanosec}.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>

#include "haptictwin/program/joint_program.hpp"

namespace haptictwin {

/// time_from_start of point k: start_offset_ns + program.time_ns[k]. The offset is the time the
/// controller takes from wherever the robot is to the program's first point (--start-time).
/// The one mapping from program time to message time (the YAML and the DDS message use it).
inline std::int64_t timeFromStart_ns(const JointProgram& program, std::size_t k,
                                     std::int64_t start_offset_ns) {
  return start_offset_ns + program.time_ns[k];
}

/// The latest time_from_start builtin_interfaces/Duration holds, ns: int32 sec, uint32 nanosec
/// in [0, 1e9).
inline constexpr std::int64_t kMaxTimeFromStart_ns = 2'147'483'647'999'999'999;

/// builtin_interfaces/msg/Duration.
struct RosDuration {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  ///< [0, 1e9)
};

/// time_from_start of point k (timeFromStart_ns) as a Duration. Throws std::runtime_error naming
/// the point (and its recording line and time) when it is beyond kMaxTimeFromStart_ns or
/// negative, and naming the start offset when that is outside [0, kMaxTimeFromStart_ns]; no
/// overflow for any inputs.
RosDuration timeFromStartDuration(const JointProgram& program, std::size_t k,
                                  std::int64_t start_offset_ns);

/// The default action: ros2_controllers' JointTrajectoryController named
/// joint_trajectory_controller (its topic is kDefaultJointTrajectoryTopic).
inline constexpr const char* kDefaultFollowJointTrajectoryAction =
    "/joint_trajectory_controller/follow_joint_trajectory";

/// Writes the JointTrajectory message, a comment line first with the `ros2 topic pub` command
/// that sends it (`file_name` in it; "" writes a placeholder). Positions in shortest round-trip
/// form, always as YAML 1.1 floats ("1.0", "-0.0", "1.0e-300": ROS 2's Python setters refuse an
/// int in a float64[]), so yaml-cpp and PyYAML read back the same doubles; joint names
/// double-quoted (a joint named `yes` or `1.0` stays a string). Throws as timeFromStartDuration,
/// and std::invalid_argument for a position that is not finite; nothing is written then.
void writeJointTrajectoryYaml(std::ostream& out, const JointProgram& program,
                              std::int64_t start_offset_ns, const std::string& file_name = "");

/// Writes the FollowJointTrajectory goal: `trajectory:` with the message above (the goal's other
/// fields keep their defaults), a comment line first with the `ros2 action send_goal` command.
void writeFollowJointTrajectoryGoalYaml(std::ostream& out, const JointProgram& program,
                                        std::int64_t start_offset_ns,
                                        const std::string& file_name = "");

}  // namespace haptictwin
