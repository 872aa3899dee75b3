// Bounds on the values of a robot model. The URDF loader checks them as it reads each joint
// (naming file, line and joint) and RobotModel checks them again when it is built, so no value a
// file or an option gives can overflow the kinematics: finite but huge origins (1e300 m) or a
// scale of 1e300 gave NaN q, qd and poses from the first step. docs/limits.md gives the reasons.
#pragma once

#include <string>

#include "haptictwin/model/joint.hpp"

namespace haptictwin {

/// Static scale range (dimensionless). The built-in models recommend 0.1 to 1.
inline constexpr double kMinModelScale = 1e-3;
inline constexpr double kMaxModelScale = 1e3;

/// Longest distance in a chain (m, after scale): any joint or tip origin's translation, their
/// sum (the chain's reach at q = 0), and any prismatic limit. A robot spans at most 1 km (the
/// largest built-in, the excavator, reaches about 12 m).
inline constexpr double kMaxModelLength_m = 1e3;

/// Largest |lower| and |upper| of a revolute joint (rad): about 159 turns; at this magnitude a
/// double still resolves 1e-13 rad. Real arms stay within a few turns.
inline constexpr double kMaxJointAngle_rad = 1e3;

/// Range of the length of a URDF joint axis before normalisation (dimensionless). Its length
/// does not matter, but outside this range it is a broken file and loses precision.
inline constexpr double kMinAxisLength = 1e-9;
inline constexpr double kMaxAxisLength = 1e9;

/// Throws ModelError "<where>: scale ..." unless kMinModelScale <= scale <= kMaxModelScale.
void checkModelScale(double scale, const std::string& where);

/// Throws ModelError "<where>: <what> <length> m ..." unless |length_m| is finite and at most
/// kMaxModelLength_m.
void checkModelLength(double length_m, const std::string& what, const std::string& where);

/// Throws ModelError "<where>: ..." unless `axis` (as given, before normalisation) is finite
/// with a length in [kMinAxisLength, kMaxAxisLength].
void checkJointAxis(const Eigen::Vector3d& axis, const std::string& where);

/// Throws ModelError "<where>: ..." unless the (scaled) joint has a finite origin within
/// kMaxModelLength_m, a unit axis, and for revolute and prismatic joints finite limits with
/// lower < upper (an empty range would lock the joint) within kMaxJointAngle_rad or
/// kMaxModelLength_m.
void checkJointValues(const Joint& joint, const std::string& where);

}  // namespace haptictwin
