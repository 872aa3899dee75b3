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
  r.limits_hit = hits.empty() ? "-" : hits;
  if (r.refused_steps) {
    r.limits_hit += "; " + std::to_string(r.refused_steps) + " refused inputs (zero wrench)";
  }
}

}  // namespace haptictwin::app
