#include "simulation_options.hpp"

#include "app_options.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

void addSimulatedRobotOptions(po::options_description& desc, HapticRobotParameters& robot,
                              std::string& sensor_bias) {
  desc.add_options()("robot-frequency", withDefault(robot.natural_frequency_hz),
                     "natural frequency of the Cartesian tracking, per axis (Hz)")(
      "robot-damping-ratio", withDefault(robot.damping_ratio),
      "damping ratio of the Cartesian tracking (dimensionless)")(
      "robot-delay", withDefault(robot.transport_delay_ms),
      "transport delay of the setpoints (ms)")(
      "sensor-noise-force", withDefault(robot.noise_force_N),
      "force/torque sensor: force noise, standard deviation per axis (N)")(
      "sensor-noise-moment", withDefault(robot.noise_moment_Nm),
      "force/torque sensor: moment noise, standard deviation per axis (N m)")(
      "sensor-bias", po::value(&sensor_bias)->default_value(sensor_bias),
      "force/torque sensor: constant bias fx,fy,fz (N),mx,my,mz (N m)")(
      "sensor-seed", po::value(&robot.seed)->default_value(robot.seed), "seed of the sensor noise");
}

void applySensorBias(const std::string& sensor_bias, HapticRobotParameters& robot) {
  const std::vector<double> bias = parseNumbers("sensor-bias", sensor_bias, 6);
  robot.bias = Eigen::Map<const Vector6d>(bias.data());
}

void addHandOptions(po::options_description& desc, OperatorParameters& hand) {
  desc.add_options()("hand-stiffness", withDefault(hand.stiffness_Npm),
                     "translational stiffness (N/m)")(
      "hand-rot-stiffness", withDefault(hand.stiffness_Nmprad), "rotational stiffness (N m/rad)")(
      "hand-damping", withDefault(hand.damping_Nspm), "translational damping (N s/m)")(
      "hand-rot-damping", withDefault(hand.damping_Nmsprad), "rotational damping (N m s/rad)")(
      "release", po::value(&hand.release_time_s)->default_value(1e300, "never"),
      "time the hand lets go of the handle (s)");
}

void addHandMotionOptions(po::options_description& desc, HandMotionOptions& m) {
  desc.add_options()("target", po::value(&m.target)->default_value(m.target),
                     "what the hand follows: waypoints or random")(
      "waypoint", po::value(&m.waypoints),
      "timed target, repeatable: t,dx,dy,dz,droll,dpitch,dyaw (s, m in H, rad about H's axes), "
      "offsets from the handle's start pose")("random-amplitude", withDefault(m.random_amplitude_m),
                                              "random target: translation amplitude (m)")(
      "random-rot-amplitude", withDefault(m.random_amplitude_rad),
      "random target: rotation amplitude (rad)")("random-bandwidth",
                                                 withDefault(m.random_bandwidth_hz),
                                                 "random target: highest frequency (Hz)")(
      "seed", po::value(&m.seed)->default_value(m.seed), "random target: seed");
}

std::vector<std::string> defaultDeviceWaypoints() {
  return {"0,0,0,0,0,0,0", "3,0.1,0,0,0,0,0", "6,0.1,0.1,0,0,0,0", "10,0,0,0,0,0,0"};
}

OperatorTarget makeHandTarget(const HandMotionOptions& m, const Eigen::Isometry3d& X_HF_start) {
  if (m.target == "random") {
    return OperatorTarget::randomMotion(X_HF_start, m.random_amplitude_m, m.random_amplitude_rad,
                                        m.random_bandwidth_hz, m.seed);
  }
  if (m.target != "waypoints") {
    throw std::invalid_argument("--target: '" + m.target + "' (known: waypoints, random)");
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
