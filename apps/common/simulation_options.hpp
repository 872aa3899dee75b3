// Options of the simulated haptic robot and the simulated operator, shared by the closed-loop
// apps, the node's in-process device and the reference device process (haptictwin-device-sim).
#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/wrench_sign.hpp"

namespace haptictwin::app {

/// What the simulated hand follows.
struct HandMotionOptions {
  /// "waypoints" (timed offsets from the start pose) or "random" (smooth random motion).
  std::string target = "waypoints";
  /// "t, dx, dy, dz, droll, dpitch, dyaw": s, m (in H), rad (about H's axes), from the start.
  std::vector<std::string> waypoints;
  double random_amplitude_m = 0.1, random_amplitude_rad = 0.2, random_bandwidth_hz = 0.5;
  unsigned seed = 1;
};

/// Their options: hapticRobotTable(), operatorTable(), handMotionTable() (option_tables.hpp).

/// The hand motion of the node's simulated devices when no --waypoint is given: 10 cm along x
/// in 3 s, 10 cm along y in the next 3 s, then back to the grip pose by 10 s.
std::vector<std::string> defaultDeviceWaypoints();

/// The hand's target about X_HF_start (the identity: offsets from wherever the hand grips).
/// Throws std::invalid_argument naming the option.
OperatorTarget makeHandTarget(const HandMotionOptions& motion, const Eigen::Isometry3d& X_HF_start);

}  // namespace haptictwin::app
