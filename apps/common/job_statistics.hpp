// What a finished batch job reports (haptictwin-batch's table, docs/batch.md), from its session
// summary.
#pragma once

#include <cstdint>
#include <string>

#include "batch_job.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/model/robot_model.hpp"

namespace haptictwin::app {

/// Fills r's steps, simulated_s (s), max_speed (the largest joint speed, rad/s or m/s),
/// refused_steps and limits_hit ("boom lower, stick upper", "-" when none, then "; N refused
/// inputs (zero wrench)" when the twin refused any).
/// The table's "limits hit" text: `hits` ("boom lower, stick upper", "" when none, shown "-"),
/// then "; N refused inputs (zero wrench)" when refused_steps > 0.
std::string limitsHitText(const std::string& hits, std::uint64_t refused_steps);

void fillJobStatistics(const SessionSummary& summary, const RobotModel& model,
                       std::uint64_t refused_steps, JobResult& r);

}  // namespace haptictwin::app
