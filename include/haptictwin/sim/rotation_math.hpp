// Small SO(3) helpers for the simulations: rotation vectors (axis * angle, rad) and back.
#pragma once

#include "haptictwin/types.hpp"

namespace haptictwin {

/// Rotation vector of R (axis * angle, angle in [0, pi]), rad.
Eigen::Vector3d calcRotationVector(const Eigen::Matrix3d& R);

/// Rotation matrix of a rotation vector (rad).
Eigen::Matrix3d calcRotationMatrix(const Eigen::Vector3d& rotation_vector);

/// Angle (rad) of the rotation between two orientations.
double calcRotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

/// Roll, pitch, yaw (rad) of R = Rz(yaw) Ry(pitch) Rx(roll), as the pose options are written
/// (makePose): pitch in [-pi/2, pi/2], roll and yaw in [-pi, pi].
Eigen::Vector3d calcRollPitchYaw(const Eigen::Matrix3d& R);

}  // namespace haptictwin
