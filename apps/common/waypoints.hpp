// The waypoints CSV of haptictwin-batch (--waypoint-tolerance, docs/batch.md): the rows that
// reduceWaypoints() (haptictwin/program/waypoint_reduction.hpp) keeps.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin::app {

/// Writes the waypoints of times (s) and q (row by row, one column per joint of `model`, rad or
/// m) within `tolerance` as CSV: time_s,q_<joint>,... and one row per kept waypoint, at 17
/// significant digits (docs/batch.md, "Outputs").
void writeWaypointsCsv(std::ostream& out, const RobotModel& model, const std::vector<double>& times,
                       const std::vector<double>& q, double tolerance);

}  // namespace haptictwin::app
