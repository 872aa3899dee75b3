// The twin's robot description for ROS 2 viewers (RViz2's RobotModel display, iviz): its URDF
// with every length scaled as the twin's model scales it (RobotModel::getScale()), so the
// drawn twin matches the chain the operator feels and the frames on /tf.
#pragma once

#include <string>

namespace haptictwin {

/// `urdf_text` with every length multiplied by `scale` (> 0): joint origins' xyz, visual and
/// collision origins' xyz, box sizes, cylinder radius and length, sphere radius, mesh scale
/// (inertials too). Angles and everything else are kept. Scale 1 returns the text unchanged.
/// Throws ModelError when the text is not URDF, std::invalid_argument for a scale that is not
/// finite and > 0.
std::string makeRobotDescription(const std::string& urdf_text, double scale);

}  // namespace haptictwin
