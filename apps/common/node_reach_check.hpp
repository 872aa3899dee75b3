// The node's check, before it ramps, that the haptic robot can reach the twin's initial flange
// pose (docs/fit.md, "In the node"): a twin placed out of reach is refused with the numbers,
// before any device, file or thread exists.
#pragma once

#include <optional>
#include <string>

#include "haptictwin/fit/haptic_robot_ik.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"
#include "node_app.hpp"

namespace haptictwin::app {

/// The haptic robot to check with (--haptic-robot and its links, default the UR16e): when
/// --haptic-robot is given, or with --device ros2 on joint states, whose FK is of that model; none
/// otherwise (the UDP and simulated devices carry no model).
std::optional<HapticRobotSpec> reachCheckRobot(const NodeOptions& o);

/// The IK of `robot` for X_HF_setpoint (m, in H). Reachable: returns the line the node prints
/// (joint margin, condition number). Otherwise throws std::runtime_error with the pose, its
/// distance against the reach, the IK's answer and the options that move the twin.
std::string checkInitialReach(const HapticRobotSpec& robot, const IkSettings& ik,
                              const Eigen::Isometry3d& X_HF_setpoint);

}  // namespace haptictwin::app
