// A simulated haptic robot (HR): tracks flange pose setpoints with second-order Cartesian
// dynamics behind a transport delay, and carries a force/torque sensor at its flange F that
// measures the operator's wrench plus a constant bias and Gaussian noise (paper Fig. 3, red).
#pragma once

#include <random>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

/// Longest transport delay accepted (ms): far beyond any robot interface (a few ms), and it bounds
/// the delay line (delay / control period setpoints).
inline constexpr double kMaxTransportDelay_ms = 1000.0;

struct HapticRobotParameters {
  /// Natural frequency of the tracking dynamics, per translational and rotational axis (Hz).
  /// Default 10 Hz: a UR16e under streamed Cartesian pose control (servoj-style, 500 Hz) follows
  /// hand-speed motion with a bandwidth of roughly 5-15 Hz; 10 Hz is in the middle.
  double natural_frequency_hz = 10.0;
  /// Damping ratio of the tracking dynamics (dimensionless). Default 0.9: well damped, a small
  /// overshoot, as a tuned industrial controller.
  double damping_ratio = 0.9;
  /// Transport delay between a setpoint and the controller acting on it (ms). Default 4 ms: two
  /// 2 ms cycles of a 500 Hz robot interface.
  double transport_delay_ms = 4.0;
  /// Standard deviation of the sensor's force noise per axis (N) and moment noise (N m).
  double noise_force_N = 0.0;
  double noise_moment_Nm = 0.0;
  /// Constant sensor bias [f (N); m (N m)], in the flange frame's H-expressed reading.
  Vector6d bias = Vector6d::Zero();
  /// Seed of the noise generator.
  unsigned seed = 1;

  /// Throws ParameterError for non-positive frequency, negative damping ratio, a delay outside
  /// [0, kMaxTransportDelay_ms] or negative noise.
  void validate() const;
};

class SimulatedHapticRobot {
 public:
  /// Starts at rest at X_HF_start. control_period_s (s) sizes the delay line.
  SimulatedHapticRobot(const HapticRobotParameters& params, double control_period_s,
                       const Eigen::Isometry3d& X_HF_start);

  /// One control period: takes the new setpoint X_HF* and advances the flange dynamics (the
  /// setpoint acts after the transport delay). Never allocates or throws.
  void step(const Eigen::Isometry3d& X_HF_setpoint) noexcept;

  /// The sensor reading for the wrench the operator applies at F, expressed in H:
  /// wrench + bias + noise. Never allocates or throws.
  Vector6d measure(const Vector6d& wrench_F_H) noexcept;

  /// Actual flange pose and its velocity [v (m/s); w (rad/s)], both in H.
  const Eigen::Isometry3d& getX_HF() const { return X_HF_; }
  const Vector6d& getVelocity_F_H() const { return velocity_; }
  const HapticRobotParameters& getParameters() const { return params_; }

 private:
  HapticRobotParameters params_;
  double dt_;
  std::vector<Eigen::Isometry3d> delay_line_;
  std::size_t delay_head_ = 0;
  Eigen::Isometry3d X_HF_;
  Vector6d velocity_ = Vector6d::Zero();
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace haptictwin
