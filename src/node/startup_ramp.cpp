#include "haptictwin/node/startup_ramp.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

// Peak of ds/dtau of the minimum-jerk profile (at tau = 1/2).
constexpr double kMinJerkPeakRate = 1.875;

}  // namespace

void RampParameters::validate(const ParameterNamer& name) const {
  requirePositiveParameter(name, "ramp parameter", "speed_mps", speed_mps, "m/s");
  requirePositiveParameter(name, "ramp parameter", "speed_radps", speed_radps, "rad/s");
  requirePositiveParameter(name, "ramp parameter", "tolerance_m", tolerance_m, "m");
  requirePositiveParameter(name, "ramp parameter", "tolerance_rad", tolerance_rad, "rad");
}

StartupRamp::StartupRamp(const RampParameters& params) : params_(params) {
  params_.validate();
}

void StartupRamp::start(const Eigen::Isometry3d& X_HF_from,
                        const Eigen::Isometry3d& X_HF_to) noexcept {
  elapsed_s_ = 0.0;
  if (!X_HF_from.matrix().allFinite() || !X_HF_to.matrix().allFinite()) {
    started_ = false;
    duration_s_ = 0.0;
    return;
  }
  started_ = true;
  p_from_ = X_HF_from.translation();
  q_from_ = Eigen::Quaterniond(X_HF_from.linear()).normalized();
  q_to_ = Eigen::Quaterniond(X_HF_to.linear()).normalized();
  X_HF_to_ = X_HF_to;
  const double distance = (X_HF_to.translation() - p_from_).norm();
  const double angle = q_from_.angularDistance(q_to_);
  duration_s_ =
      kMinJerkPeakRate * std::max(distance / params_.speed_mps, angle / params_.speed_radps);
  X_HF_cmd_ = duration_s_ > 0.0 ? X_HF_from : X_HF_to;
}

const Eigen::Isometry3d& StartupRamp::update(double dt_s) noexcept {
  if (!started_) return X_HF_cmd_;
  if (std::isfinite(dt_s) && dt_s > 0.0) elapsed_s_ += dt_s;
  if (elapsed_s_ >= duration_s_) {
    X_HF_cmd_ = X_HF_to_;  // exactly the target, no interpolation round-off
    return X_HF_cmd_;
  }
  const double tau = elapsed_s_ / duration_s_;
  const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
  X_HF_cmd_.translation() = p_from_ + s * (X_HF_to_.translation() - p_from_);
  // Eigen's slerp takes the shorter way round, matching the angle used for the duration.
  X_HF_cmd_.linear() = q_from_.slerp(s, q_to_).toRotationMatrix();
  return X_HF_cmd_;
}

bool StartupRamp::hasArrived(const Eigen::Isometry3d& X_HF_actual) const noexcept {
  if (!isCommandComplete() || !X_HF_actual.matrix().allFinite()) return false;
  const double distance = (X_HF_actual.translation() - X_HF_to_.translation()).norm();
  const double angle =
      Eigen::AngleAxisd(X_HF_to_.linear().transpose() * X_HF_actual.linear()).angle();
  return distance <= params_.tolerance_m && angle <= params_.tolerance_rad;
}

}  // namespace haptictwin
