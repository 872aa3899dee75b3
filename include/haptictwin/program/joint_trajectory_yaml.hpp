// A program as trajectory_msgs/msg/JointTrajectory in YAML (yaml-cpp's emitter): the message that
// `ros2 topic pub --once <topic> trajectory_msgs/msg/JointTrajectory "$(cat prog.yaml)"` sends,
// and the control_msgs/action/FollowJointTrajectory goal (`trajectory:` holding the same) that
// `ros2 action send_goal` sends. Position-only points (so the controller interpolates linearly:
// the path is the program's), header.stamp 0 (start on arrival), times as {sec, nanosec}.
#pragma once

#include <cstdint>
#include <ostream>

#include "haptictwin/program/joint_program.hpp"

namespace haptictwin {

/// time_from_start of point k: start_offset_ns + program.time_ns[k]. The offset is the time the
/// controller takes from wherever the robot is to the program's first point (--start-time).
/// The one mapping from program time to message time (the YAML and the DDS message use it).
inline std::int64_t timeFromStart_ns(const JointProgram& program, std::size_t k,
                                     std::int64_t start_offset_ns) {
  return start_offset_ns + program.time_ns[k];
}

/// Writes the JointTrajectory message. Numbers at 17 significant digits: yaml-cpp reads back the
/// same doubles.
void writeJointTrajectoryYaml(std::ostream& out, const JointProgram& program,
                              std::int64_t start_offset_ns);

/// Writes the FollowJointTrajectory goal: `trajectory:` with the message above.
void writeFollowJointTrajectoryGoalYaml(std::ostream& out, const JointProgram& program,
                                        std::int64_t start_offset_ns);

}  // namespace haptictwin
