// Where a program exceeds its joints' limits, and by how much (haptictwin-program's report and
// its sidecar's "check"): per joint, the segments above the velocity limit and the points above
// the acceleration limit, with the worst of each.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "haptictwin/program/joint_limits.hpp"
#include "haptictwin/program/joint_program.hpp"

namespace haptictwin {

/// The worst excess of one limit on one joint.
struct LimitExcess {
  std::size_t count = 0;        ///< segments (velocity) or points (acceleration) above the limit
  double worst_ratio = 0.0;     ///< max |value| / limit over all (also when <= 1: the margin)
  double worst_value = 0.0;     ///< the signed value there (rad/s or m/s; /s^2)
  std::size_t worst_index = 0;  ///< the segment or point
  double worst_source_time_s = 0.0;  ///< s in the recording (segment: its start point's)
  std::uint64_t worst_source_line = 0;
};

struct JointLimitCheck {
  std::string joint;
  LimitExcess velocity;
  LimitExcess acceleration;  ///< all zero when the joint has no acceleration limit
};

/// A value counts as above its limit when |value| > limit (no tolerance: the retiming produces
/// values at or below the limit as this computes them).
std::vector<JointLimitCheck> checkProgramLimits(const JointProgram& program,
                                                const std::vector<ProgramJointLimit>& limits);

/// True when no joint of `check` has a count above 0.
bool withinLimits(const std::vector<JointLimitCheck>& check);

}  // namespace haptictwin
