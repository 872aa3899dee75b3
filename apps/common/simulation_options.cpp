#include "simulation_options.hpp"

#include "app_options.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

void addSimulatedRobotOptions(po::options_description& desc, HapticRobotParameters& robot,
                              std::string& sensor_bias) {
  desc.add_options()("robot-frequency", withRange(robot.natural_frequency_hz, "robot-frequency"),
                     "natural frequency of the Cartesian tracking, per axis (Hz)")(
      "robot-damping-ratio", withRange(robot.damping_ratio, "robot-damping-ratio"),
      "damping ratio of the Cartesian tracking (dimensionless)")(
      "robot-delay", withRange(robot.transport_delay_ms, "robot-delay"),
      "transport delay of the setpoints (ms)")(
      "sensor-noise-force", withRange(robot.noise_force_N, "sensor-noise-force"),
      "force/torque sensor: force noise, standard deviation per axis (N)")(
      "sensor-noise-moment", withRange(robot.noise_moment_Nm, "sensor-noise-moment"),
      "force/torque sensor: moment noise, standard deviation per axis (N m)")(
      "sensor-bias", po::value(&sensor_bias)->default_value(sensor_bias),
      "force/torque sensor: constant bias fx,fy,fz (N),mx,my,mz (N m)")(
      "sensor-seed", countOption(robot.seed, "sensor-seed", 0, ~0u), "seed of the sensor noise");
}

void applySensorBias(const std::string& sensor_bias, HapticRobotParameters& robot) {
  const std::vector<double> bias = parseNumbers("sensor-bias", sensor_bias, 6);
  robot.bias = Eigen::Map<const Vector6d>(bias.data());
}

void addSensorReportsOption(po::options_description& desc, SensorReports& reports) {
  desc.add_options()(
      "sensor-reports",
      po::value<std::string>()
          ->default_value(toString(reports))
          ->notifier([&reports](const std::string& text) {
            reports = parseSensorReports(text, "--sensor-reports");
          }),
      "what the force/torque sensor reports: applied (the wrench the operator applies to the "
      "handle, at F in H) or reaction (its negative, negated by the node on arrival); the "
      "simulated sensor then reports it too (docs/node.md \"Wrench sign\")");
}

void addHandOptions(po::options_description& desc, OperatorParameters& hand) {
  desc.add_options()("hand-stiffness", withRange(hand.stiffness_Npm, "hand-stiffness"),
                     "translational stiffness (N/m)")(
      "hand-rot-stiffness", withRange(hand.stiffness_Nmprad, "hand-rot-stiffness"),
      "rotational stiffness (N m/rad)")("hand-damping",
                                        withRange(hand.damping_Nspm, "hand-damping"),
                                        "translational damping (N s/m)")(
      "hand-rot-damping", withRange(hand.damping_Nmsprad, "hand-rot-damping"),
      "rotational damping (N m s/rad)")(
      "release",
      po::value(&hand.release_time_s)->default_value(1e300, "never")->notifier([](double t) {
        checkOptionValue("release", t);
      }),
      "time the hand lets go of the handle (s)");
}

void addHandMotionOptions(po::options_description& desc, HandMotionOptions& m) {
  desc.add_options()("target", po::value(&m.target)->default_value(m.target),
                     "what the hand follows: waypoints or random")(
      "waypoint", po::value(&m.waypoints),
      "timed target, repeatable: t,dx,dy,dz,droll,dpitch,dyaw (s, m in H, rad about H's axes), "
      "offsets from the handle's start pose")("random-amplitude",
                                              withRange(m.random_amplitude_m, "random-amplitude"),
                                              "random target: translation amplitude (m)")(
      "random-rot-amplitude", withRange(m.random_amplitude_rad, "random-rot-amplitude"),
      "random target: rotation amplitude (rad)")(
      "random-bandwidth", withRange(m.random_bandwidth_hz, "random-bandwidth"),
      "random target: highest frequency (Hz)")("seed", countOption(m.seed, "seed", 0, ~0u),
                                               "random target: seed");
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
