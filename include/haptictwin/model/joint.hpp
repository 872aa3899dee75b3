// One movable joint of a serial chain, as stored in the immutable RobotModel.
#pragma once

#include <limits>
#include <string>

#include "haptictwin/types.hpp"

namespace haptictwin {

enum class JointType {
  kRevolute,    ///< rotation about `axis`, with position limits (rad)
  kContinuous,  ///< rotation about `axis`, no position limits
  kPrismatic,   ///< translation along `axis`, with position limits (m)
};

/// Returns "revolute", "continuous" or "prismatic".
const char* toString(JointType type);

/// The unit of a joint's position: "m" for a prismatic joint, "rad" for a revolute or continuous
/// one (a rate appends "/s", an acceleration "/s^2").
inline const char* positionUnit(JointType type) {
  return type == JointType::kPrismatic ? "m" : "rad";
}

/// The unit of a joint's velocity: "m/s" for a prismatic joint, "rad/s" otherwise.
inline const char* velocityUnit(JointType type) {
  return type == JointType::kPrismatic ? "m/s" : "rad/s";
}

/// A movable joint i of the chain. Its frame J_i is the URDF joint frame (= the child link frame
/// at q_i = 0). The chain composes as X_R,J1 * M1(q1) * X_C1,J2 * M2(q2) * ... * X_Cn,E, where
/// M_i is the joint motion and C_i = J_i * M_i(q_i) is the frame of moving body i.
struct Joint {
  std::string name;        ///< URDF joint name
  std::string child_link;  ///< URDF child link of this joint (first link of moving body i)
  JointType type = JointType::kRevolute;

  /// Pose of the joint frame J_i in the previous body frame C_{i-1} (or in R for i = 0), with
  /// the fixed joints in between merged in and translations already scaled. Units: m.
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();

  /// Unit motion axis, expressed in J_i (dimensionless; normalised by the loader).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();

  /// Position limits: rad for revolute, m for prismatic (scaled). +-infinity for continuous.
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();

  /// URDF velocity limit (rad/s or m/s, scaled for prismatic); informational, 0 when absent.
  double velocity_limit = 0.0;

  /// URDF effort limit (N m or N); informational, 0 when absent.
  double effort_limit = 0.0;

  /// True when the joint has position limits (revolute, prismatic).
  bool hasPositionLimits() const { return type != JointType::kContinuous; }

  /// The range configurations are drawn from (rad or m): the limits, or one turn [-pi, pi] for
  /// a continuous joint (every position it has, up to whole turns). The workspace sample and the
  /// IK's starts use it.
  double getSampleLower() const { return hasPositionLimits() ? lower : -EIGEN_PI; }
  double getSampleUpper() const { return hasPositionLimits() ? upper : EIGEN_PI; }

  /// Motion of the joint: X_JC(q), the pose of body frame C_i in joint frame J_i at q (rad or m).
  Eigen::Isometry3d calcMotion(double q) const;
};

}  // namespace haptictwin
