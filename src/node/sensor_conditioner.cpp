#include "haptictwin/node/sensor_conditioner.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

bool isNonNegative(double v) {
  return std::isfinite(v) && v >= 0.0;
}
bool isPositive(double v) {
  return std::isfinite(v) && v > 0.0;
}

// Continuous radial deadband: the magnitude shrinks by `db`, the direction is kept, so the output
// grows from zero at the threshold without a jump.
Eigen::Vector3d applyDeadband(const Eigen::Vector3d& v, double db) noexcept {
  const double n = v.norm();
  if (n <= db) return Eigen::Vector3d::Zero();
  return v * ((n - db) / n);
}

// Scales v down to magnitude `max` (direction kept); returns whether it did.
bool saturate(Eigen::Ref<Eigen::Vector3d> v, double max) noexcept {
  const double n = v.norm();
  if (n <= max) return false;
  v *= max / n;
  return true;
}

}  // namespace

void SensorConditioningParameters::validate(const ParameterNamer& name) const {
  const std::string what = name ? "" : "sensor conditioning parameter ";
  auto show = [&](const char* field, double v, const char* unit) {
    return describeParameter(name, field, v, unit);
  };
  auto require = [&](bool ok, const char* field, double v, const char* unit, const char* rule) {
    if (!ok) throw ParameterError(what + show(field, v, unit) + ": must be " + rule);
  };
  // A relation names both parameters: "--reject-force 1000 N must be above --saturate-force
  // 3000 N".
  auto relation = [&](bool ok, const char* field, double v, const char* rule, const char* other,
                      double w, const char* unit) {
    if (!ok) {
      throw ParameterError(what + show(field, v, unit) + " must be " + rule + " " +
                           show(other, w, unit));
    }
  };
  require(isNonNegative(tare_duration_s), "tare_duration_s", tare_duration_s, "s",
          "non-negative and finite");
  require(isPositive(tare_max_spread_N), "tare_max_spread_N", tare_max_spread_N, "N",
          "positive and finite");
  require(isPositive(tare_max_spread_Nm), "tare_max_spread_Nm", tare_max_spread_Nm, "N m",
          "positive and finite");
  require(isNonNegative(cutoff_hz), "cutoff_hz", cutoff_hz, "Hz", "non-negative and finite");
  require(isNonNegative(deadband_N), "deadband_N", deadband_N, "N", "non-negative and finite");
  require(isNonNegative(deadband_Nm), "deadband_Nm", deadband_Nm, "N m", "non-negative and finite");
  require(isPositive(max_force_N), "max_force_N", max_force_N, "N", "positive and finite");
  require(isPositive(max_moment_Nm), "max_moment_Nm", max_moment_Nm, "N m", "positive and finite");
  // A deadband at or above the saturation would zero every reading.
  relation(deadband_N < max_force_N, "deadband_N", deadband_N, "below", "max_force_N", max_force_N,
           "N");
  relation(deadband_Nm < max_moment_Nm, "deadband_Nm", deadband_Nm, "below", "max_moment_Nm",
           max_moment_Nm, "N m");
  require(std::isfinite(reject_force_N), "reject_force_N", reject_force_N, "N", "finite");
  relation(reject_force_N > max_force_N, "reject_force_N", reject_force_N, "above", "max_force_N",
           max_force_N, "N");
  require(std::isfinite(reject_moment_Nm), "reject_moment_Nm", reject_moment_Nm, "N m", "finite");
  relation(reject_moment_Nm > max_moment_Nm, "reject_moment_Nm", reject_moment_Nm, "above",
           "max_moment_Nm", max_moment_Nm, "N m");
  require(isNonNegative(max_hold_s), "max_hold_s", max_hold_s, "s", "non-negative and finite");
}

const char* toString(SensorStatus status) {
  switch (status) {
    case SensorStatus::kTaring:
      return "taring";
    case SensorStatus::kOk:
      return "ok";
    case SensorStatus::kHeld:
      return "held";
    case SensorStatus::kExpired:
      return "expired";
  }
  return "unknown";
}

SensorConditioner::SensorConditioner(const SensorConditioningParameters& params) : params_(params) {
  params_.validate();
  startTare();
}

void SensorConditioner::startTare() noexcept {
  bias_.setZero();
  output_.setZero();
  filtered_.setZero();  // the handle is at rest after a tare: the filter starts from zero
  held_for_s_ = 0.0;
  tare_elapsed_s_ = 0.0;
  tare_samples_ = 0;
  status_ = params_.tare_duration_s > 0.0 ? SensorStatus::kTaring : SensorStatus::kOk;
}

void SensorConditioner::reset() noexcept {
  num_not_finite_ = num_absurd_ = num_bad_dt_ = num_saturated_ = num_tare_restarts_ = 0;
  last_valid_dt_s_ = 0.0;
  startTare();
}

void SensorConditioner::restartTareWindow(const Vector6d& x) noexcept {
  tare_mean_ = x;
  tare_min_ = x;
  tare_max_ = x;
  tare_samples_ = 1;
}

void SensorConditioner::accumulateTare(double dt_s, const Vector6d& x) noexcept {
  if (tare_samples_ == 0) {
    restartTareWindow(x);
    tare_elapsed_s_ = dt_s;
  } else {
    tare_min_ = tare_min_.cwiseMin(x);
    tare_max_ = tare_max_.cwiseMax(x);
    const Vector6d spread = tare_max_ - tare_min_;
    if (spread.head<3>().maxCoeff() > params_.tare_max_spread_N ||
        spread.tail<3>().maxCoeff() > params_.tare_max_spread_Nm) {
      // The handle moved: the window so far is not a rest reading. This reading opens a new one.
      ++num_tare_restarts_;
      restartTareWindow(x);
      tare_elapsed_s_ = dt_s;
    } else {
      // Running mean: a constant reading gives exactly that constant (no summation round-off).
      ++tare_samples_;
      tare_mean_ += (x - tare_mean_) / static_cast<double>(tare_samples_);
      tare_elapsed_s_ += dt_s;
    }
  }
  if (tare_elapsed_s_ >= params_.tare_duration_s) {
    bias_ = tare_mean_;
    status_ = SensorStatus::kOk;  // this reading only completed the tare; the output stays zero
  }
}

void SensorConditioner::reject(double held_increment_s) noexcept {
  // While taring the output is zero anyway and a bad reading just does not count towards the tare.
  if (status_ == SensorStatus::kTaring) return;
  held_for_s_ += held_increment_s;
  if (held_for_s_ > params_.max_hold_s) {
    // Too long without a trustworthy reading: rendering a stale push would move the arm on its own.
    status_ = SensorStatus::kExpired;
    output_.setZero();
  } else {
    status_ = SensorStatus::kHeld;
  }
}

const Vector6d& SensorConditioner::update(double dt_s, const Vector6d& raw_F_H) noexcept {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    ++num_bad_dt_;
    // The elapsed time is unknown: assume one loop period; without one, assume the hold is over.
    reject(last_valid_dt_s_ > 0.0 ? last_valid_dt_s_ : std::numeric_limits<double>::infinity());
    return output_;
  }
  last_valid_dt_s_ = dt_s;
  if (!raw_F_H.allFinite()) {
    ++num_not_finite_;
    reject(dt_s);
    return output_;
  }
  if (raw_F_H.head<3>().norm() > params_.reject_force_N ||
      raw_F_H.tail<3>().norm() > params_.reject_moment_Nm) {
    ++num_absurd_;
    reject(dt_s);
    return output_;
  }

  if (status_ == SensorStatus::kTaring) {
    accumulateTare(dt_s, raw_F_H);
    return output_;
  }

  // The filter advances by the time since the last accepted reading, so rejected readings do not
  // change its time constant; after a long gap alpha -> 1 and the stale state is forgotten.
  const double filter_dt_s = held_for_s_ + dt_s;
  held_for_s_ = 0.0;
  const Vector6d x = raw_F_H - bias_;
  if (params_.cutoff_hz > 0.0) {
    // Exact discretisation of a first-order lag for this dt: the same response at any loop rate.
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * params_.cutoff_hz * filter_dt_s);
    filtered_ += alpha * (x - filtered_);
  } else {
    filtered_ = x;
  }

  output_.head<3>() = applyDeadband(filtered_.head<3>(), params_.deadband_N);
  output_.tail<3>() = applyDeadband(filtered_.tail<3>(), params_.deadband_Nm);
  const bool saturated_f = saturate(output_.head<3>(), params_.max_force_N);
  const bool saturated_m = saturate(output_.tail<3>(), params_.max_moment_Nm);
  if (saturated_f || saturated_m) ++num_saturated_;
  status_ = SensorStatus::kOk;
  return output_;
}

}  // namespace haptictwin
