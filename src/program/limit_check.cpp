#include "haptictwin/program/limit_check.hpp"

#include <cmath>
#include <stdexcept>

namespace haptictwin {
namespace {

// Counts `value` against `limit` (> 0) at `index`, and keeps the worst ratio.
void account(LimitExcess& e, double value, double limit, std::size_t index,
             const JointProgram& program) {
  const double ratio = std::abs(value) / limit;
  if (std::abs(value) > limit) ++e.count;
  if (ratio > e.worst_ratio || (e.worst_ratio == 0.0 && index == 0)) {
    e.worst_ratio = ratio;
    e.worst_value = value;
    e.worst_index = index;
    e.worst_source_time_s = program.source_time_s[index];
    e.worst_source_line = program.source_line[index];
  }
}

}  // namespace

std::vector<JointLimitCheck> checkProgramLimits(const JointProgram& program,
                                                const std::vector<ProgramJointLimit>& limits) {
  if (limits.size() != program.numJoints()) {
    throw std::invalid_argument("checkProgramLimits: " + std::to_string(limits.size()) +
                                " limits for " + std::to_string(program.numJoints()) + " joints");
  }
  for (const ProgramJointLimit& l : limits) {
    if (!(l.max_velocity > 0.0) || !std::isfinite(l.max_velocity) || !(l.max_acceleration >= 0.0) ||
        !std::isfinite(l.max_acceleration)) {
      throw std::invalid_argument("joint " + l.joint +
                                  ": limits must be finite, velocity > 0 and "
                                  "acceleration >= 0 (0: none)");
    }
  }
  std::vector<JointLimitCheck> out(limits.size());
  for (std::size_t j = 0; j < limits.size(); ++j) {
    out[j].joint = program.joint_names[j];
    if (program.numSegments() == 0) continue;
    for (std::size_t k = 0; k < program.numSegments(); ++k) {
      account(out[j].velocity, program.segmentVelocity(k, j), limits[j].max_velocity, k, program);
    }
    if (limits[j].max_acceleration > 0.0) {
      for (std::size_t k = 0; k < program.numPoints(); ++k) {
        account(out[j].acceleration, program.pointAcceleration(k, j), limits[j].max_acceleration, k,
                program);
      }
    }
  }
  return out;
}

bool withinLimits(const std::vector<JointLimitCheck>& check) {
  for (const JointLimitCheck& c : check) {
    if (c.velocity.count > 0 || c.acceleration.count > 0) return false;
  }
  return true;
}

}  // namespace haptictwin
