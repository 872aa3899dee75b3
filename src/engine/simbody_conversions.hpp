// Eigen <-> SimTK conversions of vectors and rigid transforms, for the two places that see
// Simbody: the Simbody engine and the desktop view (Simbody's Visualizer). Internal (Simbody's
// headers are not part of our public include tree).
#pragma once

#include <Simbody.h>

#include <Eigen/Geometry>

namespace haptictwin::detail {

inline SimTK::Vec3 toVec3(const Eigen::Vector3d& v) {
  return SimTK::Vec3(v.x(), v.y(), v.z());
}

/// The same rigid transform X (m), rotation and translation.
inline SimTK::Transform toTransform(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  SimTK::Mat33 m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = R(r, c);
  }
  return SimTK::Transform(SimTK::Rotation(m, true), toVec3(X.translation()));
}

/// Writes X (m) into `out` in place: no allocation, for the real-time path.
inline void toIsometry(const SimTK::Transform& X, Eigen::Isometry3d& out) {
  const SimTK::Mat33& R = X.R().asMat33();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = R(r, c);
    out.translation()[r] = X.p()[r];
  }
}

}  // namespace haptictwin::detail
