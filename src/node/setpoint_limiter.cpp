#include "haptictwin/node/setpoint_limiter.hpp"

#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

enum class Bound { kNone, kStep, kSpeed };

// The bound that applies to a motion of `distance` this cycle, and the allowed amount.
Bound selectBound(double distance, double max_step, double max_speed, double dt_s,
                  double& allowed) noexcept {
  const double speed_step = max_speed * dt_s;
  const bool speed_tighter = speed_step < max_step;
  allowed = speed_tighter ? speed_step : max_step;
  if (distance <= allowed) return Bound::kNone;
  return speed_tighter ? Bound::kSpeed : Bound::kStep;
}

}  // namespace

void SetpointLimits::validate(const ParameterNamer& name) const {
  auto require = [&](double value, const char* field, const char* unit) {
    requirePositiveParameter(name, "setpoint limit", field, value, unit);
  };
  require(max_step_m, "max_step_m", "m");
  require(max_step_rad, "max_step_rad", "rad");
  require(max_speed_mps, "max_speed_mps", "m/s");
  require(max_speed_radps, "max_speed_radps", "rad/s");
}

SetpointLimiter::SetpointLimiter(const SetpointLimits& limits, const Eigen::Isometry3d& X_HF_start)
    : limits_(limits), X_HF_(X_HF_start) {
  limits_.validate();
}

void SetpointLimiter::reset(const Eigen::Isometry3d& X_HF) noexcept {
  X_HF_ = X_HF;
  num_step_limited_ = num_speed_limited_ = num_rejected_ = 0;
}

const Eigen::Isometry3d& SetpointLimiter::limit(double dt_s,
                                                const Eigen::Isometry3d& X_HF_desired) noexcept {
  // A zero or unknown dt allows no motion to be justified; a NaN pose would reach the robot.
  if (!std::isfinite(dt_s) || !(dt_s > 0.0) || !X_HF_desired.matrix().allFinite()) {
    ++num_rejected_;
    return X_HF_;
  }

  bool step_limited = false, speed_limited = false;
  auto note = [&](Bound b) {
    step_limited |= b == Bound::kStep;
    speed_limited |= b == Bound::kSpeed;
  };

  // Translation: along the straight line to the desired position.
  const Eigen::Vector3d p_err = X_HF_desired.translation() - X_HF_.translation();
  double allowed_m = 0.0;
  const Bound bound_p =
      selectBound(p_err.norm(), limits_.max_step_m, limits_.max_speed_mps, dt_s, allowed_m);
  note(bound_p);
  if (bound_p == Bound::kNone) {
    X_HF_.translation() = X_HF_desired.translation();
  } else {
    X_HF_.translation() += p_err * (allowed_m / p_err.norm());
  }

  // Rotation: about the axis of the relative rotation, expressed in the previous output's frame.
  const Eigen::Matrix3d R_prev = X_HF_.linear();
  const Eigen::AngleAxisd rel(R_prev.transpose() * X_HF_desired.linear());
  double allowed_rad = 0.0;
  const Bound bound_r =
      selectBound(rel.angle(), limits_.max_step_rad, limits_.max_speed_radps, dt_s, allowed_rad);
  note(bound_r);
  if (bound_r == Bound::kNone) {
    X_HF_.linear() = X_HF_desired.linear();
  } else {
    // Via a normalised quaternion, so repeated partial steps do not drift from SO(3).
    const Eigen::Quaterniond q = (Eigen::Quaterniond(R_prev) *
                                  Eigen::Quaterniond(Eigen::AngleAxisd(allowed_rad, rel.axis())))
                                     .normalized();
    X_HF_.linear() = q.toRotationMatrix();
  }

  if (step_limited) ++num_step_limited_;
  if (speed_limited) ++num_speed_limited_;
  return X_HF_;
}

}  // namespace haptictwin
