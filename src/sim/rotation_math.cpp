#include "haptictwin/sim/rotation_math.hpp"

#include <algorithm>
#include <cmath>

namespace haptictwin {

Eigen::Vector3d calcRotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d calcRotationMatrix(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

double calcRotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

Eigen::Vector3d calcRollPitchYaw(const Eigen::Matrix3d& R) {
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)),
                         std::asin(std::max(-1.0, std::min(1.0, -R(2, 0)))),
                         std::atan2(R(1, 0), R(0, 0)));
}

}  // namespace haptictwin
