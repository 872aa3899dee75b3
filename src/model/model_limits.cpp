#include "haptictwin/model/model_limits.hpp"

#include <algorithm>
#include <cmath>

#include "haptictwin/errors.hpp"
#include "urdf_text.hpp"

namespace haptictwin {
void checkModelScale(double scale, const std::string& where) {
  if (!(scale >= kMinModelScale && scale <= kMaxModelScale)) {
    throw ModelError(where + ": scale must be a finite number in [" +
                     detail::formatValue(kMinModelScale) + ", " +
                     detail::formatValue(kMaxModelScale) + "], got " + detail::formatValue(scale));
  }
}

void checkModelLength(double length_m, const std::string& what, const std::string& where) {
  if (!std::isfinite(length_m)) {
    throw ModelError(where + ": " + what + " is not finite (" + detail::formatValue(length_m) +
                     ")");
  }
  if (std::abs(length_m) > kMaxModelLength_m) {
    throw ModelError(where + ": " + what + " " + detail::formatValue(length_m) +
                     " m (after scale) exceeds " + detail::formatValue(kMaxModelLength_m) +
                     " m, the bound on any length of a robot");
  }
}

void checkJointAxis(const Eigen::Vector3d& axis, const std::string& where) {
  const double length = axis.allFinite() ? axis.stableNorm() : std::nan("");
  if (!(length >= kMinAxisLength && length <= kMaxAxisLength)) {
    throw ModelError(where + ": a movable joint needs an axis of length in [" +
                     detail::formatValue(kMinAxisLength) + ", " +
                     detail::formatValue(kMaxAxisLength) + "], got [" +
                     detail::formatValue(axis.x()) + " " + detail::formatValue(axis.y()) + " " +
                     detail::formatValue(axis.z()) + "]");
  }
}

void checkJointValues(const Joint& joint, const std::string& where) {
  if (!joint.X_PJ.matrix().allFinite()) throw ModelError(where + ": origin is not finite");
  checkModelLength(joint.X_PJ.translation().stableNorm(), "origin distance", where);
  if (!joint.axis.allFinite() || std::abs(joint.axis.norm() - 1.0) > 1e-12) {
    throw ModelError(where + ": axis must be a unit vector");
  }
  if (!joint.hasPositionLimits()) return;
  const std::string range =
      "[" + detail::formatValue(joint.lower) + ", " + detail::formatValue(joint.upper) + "]";
  if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper)) {
    throw ModelError(where + ": position limits must be finite, got " + range);
  }
  if (joint.lower > joint.upper) {
    throw ModelError(where + ": lower limit " + detail::formatValue(joint.lower) +
                     " > upper limit " + detail::formatValue(joint.upper));
  }
  if (joint.lower == joint.upper) {
    throw ModelError(where + ": empty range " + range + " (lower == upper): the joint could not " +
                     "move; give lower < upper, or make the joint fixed");
  }
  if (joint.type == JointType::kPrismatic) {
    checkModelLength(joint.lower, "lower limit", where);
    checkModelLength(joint.upper, "upper limit", where);
  } else if (std::max(std::abs(joint.lower), std::abs(joint.upper)) > kMaxJointAngle_rad) {
    throw ModelError(where + ": limits " + range + " rad exceed " +
                     detail::formatValue(kMaxJointAngle_rad) +
                     " rad, the bound on a revolute joint's range");
  }
}

}  // namespace haptictwin
