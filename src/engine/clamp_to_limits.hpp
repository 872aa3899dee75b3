// Clamping q onto the joint limits after a step (paper Algorithm 1, line 14), the same in both
// engines and in the StopStepper.
#pragma once

#include <algorithm>

#include "haptictwin/model/joint.hpp"

namespace haptictwin::detail {

/// q (rad or m) clamped into [lower, upper] (rad or m, lower <= upper). A NaN q stays NaN, for
/// the step guard to see.
inline double clampToLimits(double q, double lower, double upper) {
  return std::clamp(q, lower, upper);
}

/// The same with the joint's limits; q unchanged for a joint without position limits.
inline double clampToLimits(double q, const Joint& joint) {
  return joint.hasPositionLimits() ? clampToLimits(q, joint.lower, joint.upper) : q;
}

}  // namespace haptictwin::detail
