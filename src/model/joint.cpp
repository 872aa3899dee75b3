#include "haptictwin/model/joint.hpp"

namespace haptictwin {

const char* toString(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "unknown";
}

Eigen::Isometry3d Joint::calcMotion(double q) const {
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  if (type == JointType::kPrismatic) {
    X_JC.translation() = q * axis;
  } else {
    X_JC.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return X_JC;
}

}  // namespace haptictwin
