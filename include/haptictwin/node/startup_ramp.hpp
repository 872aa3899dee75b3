// Before rendering starts, the haptic robot has to be brought from wherever it is to the twin's
// initial flange pose: a jump would be a violent motion, so the setpoint follows a smooth
// minimum-jerk profile whose peak speed is bounded, and rendering waits until the robot has
// actually arrived.
#pragma once

#include "haptictwin/errors.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

struct RampParameters {
  /// Peak translational speed of the ramp (m/s).
  double speed_mps = 0.05;
  /// Peak rotational speed of the ramp (rad/s).
  double speed_radps = 0.3;
  /// Arrival tolerance on the actual flange position (m).
  double tolerance_m = 0.002;
  /// Arrival tolerance on the actual flange orientation (rad).
  double tolerance_rad = 0.01;

  /// Throws ParameterError naming the field and its value unless every value is positive and
  /// finite.
  void validate(const ParameterNamer& name = {}) const;
};

class StartupRamp {
 public:
  /// Validates the parameters (throws ParameterError). No ramp is running until start().
  explicit StartupRamp(const RampParameters& params);

  /// Starts a ramp from X_HF_from (where the robot is) to X_HF_to (the twin's initial flange
  /// pose). Duration T = 1.875 * max(distance / speed_mps, angle / speed_radps), so the peak
  /// speed of the minimum-jerk profile equals the bound; T = 0 if already there. Poses that are
  /// not finite leave no ramp running (isCommandComplete() stays false).
  void start(const Eigen::Isometry3d& X_HF_from, const Eigen::Isometry3d& X_HF_to) noexcept;

  /// Advances by dt_s (s; <= 0 or not finite: no advance) and returns the commanded pose:
  /// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, tau = t / T, position interpolated linearly and
  /// orientation by slerp; exactly X_HF_to from t >= T on. Never allocates or throws.
  const Eigen::Isometry3d& update(double dt_s) noexcept;

  /// True once the commanded pose has reached the target.
  bool isCommandComplete() const { return started_ && elapsed_s_ >= duration_s_; }
  /// True when the command is complete and X_HF_actual is within the tolerances of the target.
  bool hasArrived(const Eigen::Isometry3d& X_HF_actual) const noexcept;

  double getDuration_s() const { return duration_s_; }
  /// Time since start() (s); keeps counting after the command is complete.
  double getElapsed_s() const { return elapsed_s_; }
  const Eigen::Isometry3d& getTarget() const { return X_HF_to_; }
  /// The latest commanded pose.
  const Eigen::Isometry3d& getOutput() const { return X_HF_cmd_; }
  const RampParameters& getParameters() const { return params_; }

 private:
  RampParameters params_;
  bool started_ = false;
  Eigen::Vector3d p_from_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_from_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_to_ = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d X_HF_to_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_HF_cmd_ = Eigen::Isometry3d::Identity();
  double duration_s_ = 0.0;
  double elapsed_s_ = 0.0;
};

}  // namespace haptictwin
