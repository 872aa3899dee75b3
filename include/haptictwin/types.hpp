// Common numeric types and the spatial conventions used everywhere in HapticTwin.
//
// Frame names follow the monogram notation: X_AB is the pose of frame B measured in frame A
// (it maps coordinates in B to coordinates in A: p_A = X_AB * p_B); p_AB_C is the position of
// point B from point A expressed in frame C (the last subscript is omitted when it is A);
// R_AB is the rotation part of X_AB. The paper's T_B^A is our X_AB.
//
// Frames: H haptic robot base, F haptic robot flange (= force/torque sensor), R twin base
// (the programmed robot's base link), E twin end effector (the handle).
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace haptictwin {

/// A 6-vector [x y z | x y z]. For wrenches the order is [force (N); moment (N m)]; for
/// spatial velocities [linear (m/s); angular (rad/s)], matching the paper's eq. 7 and 10.
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Geometric Jacobian of E in R: maps qd to [v_RE (m/s); w_RE (rad/s)], both expressed in R.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Where a joint sits with respect to its position limits.
enum class LimitState : std::int8_t {
  kAtLower = -1,  ///< at (within the contact tolerance of) its lower limit
  kFree = 0,      ///< strictly inside its range, or the joint has no position limits
  kAtUpper = 1,   ///< at (within the contact tolerance of) its upper limit
};

}  // namespace haptictwin
