// The haptic robot's own model: a built-in model or a URDF, from its base link H to its flange
// link F, never scaled. The ROS 2 device's joint-state FK, the workspace fit check and the node's
// reachability check load it the one way.
#pragma once

#include <string>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

/// Which robot is the haptic robot, and its chain.
struct HapticRobotSpec {
  std::string model = "ur16e";  ///< a built-in model's name, or else a URDF file
  std::string base_link;        ///< frame H; empty: the model's own base
  std::string flange_link;      ///< frame F; empty: the model's own tip
};

/// Loads `spec` at scale 1. Throws ModelError naming the model, file or link.
RobotModel loadHapticRobotModel(const HapticRobotSpec& spec);

/// Where the haptic robot's IK starts (rad or m): a built-in model's home on its own chain, else
/// the model's default configuration (0, or mid-range).
Eigen::VectorXd hapticRobotHome(const HapticRobotSpec& spec, const RobotModel& model);

}  // namespace haptictwin
