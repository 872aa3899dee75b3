// The haptic robot's own model: a built-in model or a URDF, from its base link H to its flange
// link F, never scaled. The ROS 2 device's joint-state FK, the workspace fit check and the node's
// reachability check load it the one way.
#pragma once

#include <string>

#include "haptictwin/model/haptic_robot_spec.hpp"
#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

/// Loads `spec` at scale 1. Throws ModelError naming the model, file or link.
RobotModel loadHapticRobotModel(const HapticRobotSpec& spec);

/// Where the haptic robot's IK starts (rad or m): a built-in model's home on its own chain, else
/// the model's default configuration (0, or mid-range).
Eigen::VectorXd hapticRobotHome(const HapticRobotSpec& spec, const RobotModel& model);

}  // namespace haptictwin
