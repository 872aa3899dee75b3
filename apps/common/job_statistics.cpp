#include "job_statistics.hpp"

#include <algorithm>
#include <string>

namespace haptictwin::app {

void fillJobStatistics(const SessionSummary& summary, const RobotModel& model,
                       std::uint64_t refused_steps, JobResult& r) {
  r.steps = summary.getNumSteps();
  r.simulated_s = summary.getSimulatedTime();
  r.refused_steps = refused_steps;
  std::string hits;
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const JointStats& s = summary.getJointStats()[static_cast<std::size_t>(i)];
    r.max_speed = std::max(r.max_speed, s.max_speed);
    if (s.steps_at_lower) hits += (hits.empty() ? "" : ", ") + model.getJoint(i).name + " lower";
    if (s.steps_at_upper) hits += (hits.empty() ? "" : ", ") + model.getJoint(i).name + " upper";
  }
  r.limits_hit = limitsHitText(hits, r.refused_steps);
}

std::string limitsHitText(const std::string& hits, std::uint64_t refused_steps) {
  std::string text = hits.empty() ? "-" : hits;
  if (refused_steps) text += "; " + std::to_string(refused_steps) + " refused inputs (zero wrench)";
  return text;
}

}  // namespace haptictwin::app
