#include "waypoints.hpp"

#include "haptictwin/program/waypoint_reduction.hpp"

namespace haptictwin::app {

void writeWaypointsCsv(std::ostream& out, const RobotModel& model, const std::vector<double>& times,
                       const std::vector<double>& q, double tolerance) {
  const std::size_t n = static_cast<std::size_t>(model.getNumJoints());
  out << "time_s";
  for (const Joint& j : model.getJoints()) out << ",q_" << j.name;
  out << "\n";
  out.precision(17);
  for (std::size_t row : reduceWaypoints(times, q, n, tolerance)) {
    out << times[row];
    for (std::size_t j = 0; j < n; ++j) out << "," << q[row * n + j];
    out << "\n";
  }
}

}  // namespace haptictwin::app
