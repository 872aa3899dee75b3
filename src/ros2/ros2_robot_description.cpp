#include "haptictwin/ros2/ros2_robot_description.hpp"

#include <cmath>
#include <stdexcept>

namespace haptictwin {

std::string makeRobotDescription(const std::string& urdf_text, double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    throw std::invalid_argument("robot description scale " + std::to_string(scale) +
                                " must be finite and > 0");
  }
  if (scale == 1.0) return urdf_text;
  throw std::logic_error("makeRobotDescription: scale != 1 not implemented yet");
}

}  // namespace haptictwin
