// Joint-space waypoints of a trajectory: the few rows a robot program needs to follow the
// trajectory within a tolerance (haptictwin-batch --waypoint-tolerance, haptictwin-program
// --tolerance; docs/program.md).
#pragma once

#include <cstddef>
#include <vector>

namespace haptictwin {

/// Joint-space waypoints within `tolerance` (rad or m: max over joints of the distance, at each
/// sample's time, to the piecewise-linear path through the kept points; Ramer-Douglas-Peucker).
/// q is stored row by row: q[row * num_joints + joint]. Returns the kept row indices, first and
/// last always included.
std::vector<std::size_t> reduceWaypoints(const std::vector<double>& times,
                                         const std::vector<double>& q, std::size_t num_joints,
                                         double tolerance);

}  // namespace haptictwin
