#include "simulation_options.hpp"

#include "app_options.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

std::vector<std::string> defaultDeviceWaypoints() {
  return {"0,0,0,0,0,0,0", "3,0.1,0,0,0,0,0", "6,0.1,0.1,0,0,0,0", "10,0,0,0,0,0,0"};
}

OperatorTarget makeHandTarget(const HandMotionOptions& m, const Eigen::Isometry3d& X_HF_start) {
  if (m.target == "random") {
    return OperatorTarget::randomMotion(X_HF_start, m.random_amplitude_m, m.random_amplitude_rad,
                                        m.random_bandwidth_hz, m.seed);
  }
  if (m.target != "waypoints") {
    throw std::invalid_argument("--target: " + quoteInput(m.target) +
                                " (known: waypoints, random)");
  }
  std::vector<TimedPose> poses;
  for (const std::string& w : m.waypoints) {
    const std::vector<double> v = parseNumbers("waypoint", w, 7);
    TimedPose p;
    p.time_s = v[0];
    p.X_HT = X_HF_start;
    p.X_HT.translation() += Eigen::Vector3d(v[1], v[2], v[3]);
    p.X_HT.linear() = makePose(0, 0, 0, v[4], v[5], v[6]).linear() * X_HF_start.linear();
    poses.push_back(p);
  }
  if (poses.empty()) throw std::invalid_argument("--waypoint: the scenario has no waypoints");
  return OperatorTarget::waypoints(std::move(poses));
}

}  // namespace haptictwin::app
