// Last line of defence on the flange pose setpoint X_HF* streamed to the haptic robot: whatever
// the twin (or a bug upstream) asks for, the commanded pose moves by a bounded step per cycle and
// at a bounded speed, so a jump in the setpoint cannot become a violent motion of the arm with
// the operator's hand on it.
#pragma once

#include <cstdint>
#include "haptictwin/errors.hpp"

#include "haptictwin/types.hpp"

namespace haptictwin {

struct SetpointLimits {
  /// Largest translation of the setpoint per cycle, whatever the cycle's dt (m).
  double max_step_m = 0.005;
  /// Largest rotation of the setpoint per cycle (rad).
  double max_step_rad = 0.02;
  /// Largest translational speed of the setpoint (m/s).
  double max_speed_mps = 1.0;
  /// Largest rotational speed of the setpoint (rad/s).
  double max_speed_radps = 3.0;

  /// Throws ParameterError naming the field and its value unless every bound is positive and
  /// finite.
  void validate(const ParameterNamer& name = {}) const;
};

class SetpointLimiter {
 public:
  /// Validates the limits (throws ParameterError); the output starts at X_HF_start, where the
  /// haptic robot is.
  SetpointLimiter(const SetpointLimits& limits, const Eigen::Isometry3d& X_HF_start);

  /// Moves the output towards X_HF_desired by at most min(max_step, max_speed * dt_s) in
  /// translation (along the straight line) and in rotation (about the axis of
  /// R_prev^T R_desired); dt_s (s) is the time since the previous call. A non-finite desired
  /// pose, or a dt_s that is <= 0 or not finite, keeps the previous output (counted as rejected).
  /// Never allocates or throws.
  const Eigen::Isometry3d& limit(double dt_s, const Eigen::Isometry3d& X_HF_desired) noexcept;

  /// Restarts from X_HF (where the robot is now); counters zero.
  void reset(const Eigen::Isometry3d& X_HF) noexcept;

  /// The limited setpoint X_HF*.
  const Eigen::Isometry3d& getOutput() const { return X_HF_; }
  const SetpointLimits& getLimits() const { return limits_; }
  /// Cycles in which the per-cycle step bound was the one that acted (translation or rotation).
  std::uint64_t getNumStepLimited() const { return num_step_limited_; }
  /// Cycles in which the speed bound was the one that acted (translation or rotation).
  std::uint64_t getNumSpeedLimited() const { return num_speed_limited_; }
  std::uint64_t getNumRejected() const { return num_rejected_; }

 private:
  SetpointLimits limits_;
  Eigen::Isometry3d X_HF_;
  std::uint64_t num_step_limited_ = 0, num_speed_limited_ = 0, num_rejected_ = 0;
};

}  // namespace haptictwin
