// Joint-space waypoints of a trajectory (haptictwin-batch --waypoint-tolerance, docs/batch.md):
// the few rows a robot program needs to follow the trajectory within a tolerance.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin::app {

/// Joint-space waypoints within `tolerance` (rad or m: max over joints of the distance to the
/// piecewise-linear path through the kept points; Ramer-Douglas-Peucker). Returns the kept row
/// indices, first and last always included.
std::vector<std::size_t> reduceWaypoints(const std::vector<double>& times,
                                         const std::vector<std::vector<double>>& q,
                                         double tolerance);

/// reduceWaypoints() on q stored row by row in one vector: q[row * num_joints + joint].
std::vector<std::size_t> reduceWaypoints(const std::vector<double>& times,
                                         const std::vector<double>& q, std::size_t num_joints,
                                         double tolerance);

/// Writes the waypoints of times (s) and q (row by row, one column per joint of `model`, rad or
/// m) within `tolerance` as CSV: time_s,q_<joint>,... and one row per kept waypoint, at 17
/// significant digits (docs/batch.md, "Outputs").
void writeWaypointsCsv(std::ostream& out, const RobotModel& model, const std::vector<double>& times,
                       const std::vector<double>& q, double tolerance);

}  // namespace haptictwin::app
