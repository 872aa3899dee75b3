// Which robot is the haptic robot: its model and its chain from H to F. The one description the
// ROS 2 device's joint-state forward kinematics, the workspace fit check and the node's reach
// check share (the node's --haptic-robot options; loadHapticRobotModel loads it).
#pragma once

#include <string>

namespace haptictwin {

/// The haptic robot's model and chain; never scaled (a real robot).
struct HapticRobotSpec {
  std::string model = "ur16e";  ///< a built-in model's name, or else a URDF file
  std::string base_link;        ///< frame H; empty: the model's own base
  std::string flange_link;      ///< frame F; empty: the model's own tip
};

}  // namespace haptictwin
