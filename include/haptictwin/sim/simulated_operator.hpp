// A simulated operator: the hand-arm system as a 6-D spring-damper that pulls the handle (the
// haptic robot's flange F) towards a scripted target pose, with the applied force and moment
// saturated at F_max and M_max (paper Fig. 7).
#pragma once

#include <limits>
#include <random>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

struct OperatorParameters {
  /// Hand-arm stiffness, translational (N/m) and rotational (N m/rad).
  double stiffness_Npm = 300.0;
  double stiffness_Nmprad = 8.0;
  /// Hand-arm damping, translational (N s/m) and rotational (N m s/rad).
  double damping_Nspm = 30.0;
  double damping_Nmsprad = 0.5;
  /// Saturation of the applied force magnitude (N) and moment magnitude (N m); infinity: none.
  double max_force_N = std::numeric_limits<double>::infinity();
  double max_moment_Nm = std::numeric_limits<double>::infinity();
  /// From this time on (s) the hand lets go of the handle: zero wrench.
  double release_time_s = std::numeric_limits<double>::infinity();

  /// Throws ParameterError for negative or non-finite stiffness/damping, or non-positive limits.
  void validate() const;
};

/// A target pose at a time (s); poses are of the handle F in H.
struct TimedPose {
  double time_s = 0.0;
  Eigen::Isometry3d X_HT = Eigen::Isometry3d::Identity();
};

/// Where the hand wants the handle to be, as a function of time.
class OperatorTarget {
 public:
  /// Timed waypoints: linear in position, slerp in orientation, held before the first and after
  /// the last. Times must increase strictly (throws std::invalid_argument naming the index).
  static OperatorTarget waypoints(std::vector<TimedPose> poses);

  /// Smooth random motion about `center`: each position axis and each rotation-vector axis is a
  /// sum of three sinusoids with random frequencies in [0.05, bandwidth_hz] Hz and random
  /// phases, scaled to the amplitudes (m, rad). Reproducible from `seed`.
  static OperatorTarget randomMotion(const Eigen::Isometry3d& center, double amplitude_m,
                                     double amplitude_rad, double bandwidth_hz, unsigned seed);

  /// The target X_HT at time t_s. Never allocates or throws.
  Eigen::Isometry3d calcTarget(double t_s) const noexcept;

 private:
  std::vector<TimedPose> waypoints_;
  Eigen::Isometry3d center_ = Eigen::Isometry3d::Identity();
  // randomMotion: per axis (6) three (amplitude, angular frequency rad/s, phase) terms.
  Eigen::Matrix<double, 6, 3> amp_ = Eigen::Matrix<double, 6, 3>::Zero();
  Eigen::Matrix<double, 6, 3> omega_ = Eigen::Matrix<double, 6, 3>::Zero();
  Eigen::Matrix<double, 6, 3> phase_ = Eigen::Matrix<double, 6, 3>::Zero();
  bool random_ = false;
};

class SimulatedOperator {
 public:
  SimulatedOperator(const OperatorParameters& params, OperatorTarget target);

  /// The wrench the hand applies at F, expressed in H, given the handle's pose X_HF and its
  /// velocity [v; w] in H at time t_s. Never allocates or throws.
  Vector6d calcWrench_F_H(double t_s, const Eigen::Isometry3d& X_HF,
                          const Vector6d& velocity_F_H) const noexcept;

  const OperatorParameters& getParameters() const { return params_; }
  const OperatorTarget& getTarget() const { return target_; }

 private:
  OperatorParameters params_;
  OperatorTarget target_;
};

}  // namespace haptictwin
