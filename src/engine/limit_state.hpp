// Where a joint sits with respect to its limits: the one classification both engines report
// (Engine::getLimitStates) and the reference engine's contact set is built from (paper eq. 14,
// 16).
#pragma once

#include "haptictwin/model/joint.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin::detail {

/// kAtUpper when q (rad or m) is within `tol` (rad or m, TwinParameters::limit_contact_tolerance)
/// of the upper limit, else kAtLower within `tol` of the lower one, else kFree; always kFree for
/// a joint without position limits. Upper first: a range narrower than 2 tol reads as upper.
inline LimitState classifyLimit(const Joint& joint, double q, double tol) {
  if (!joint.hasPositionLimits()) return LimitState::kFree;
  if (q >= joint.upper - tol) return LimitState::kAtUpper;
  if (q <= joint.lower + tol) return LimitState::kAtLower;
  return LimitState::kFree;
}

}  // namespace haptictwin::detail
