// Conditioning of the raw force/torque reading before it reaches the twin: the sensor's reading
// at the flange F, expressed in H, carries a bias (it drifts between sessions, so it is estimated
// at start-up while the handle is at rest), noise, and the occasional glitch (NaN from a dropped
// packet, a spike from a cable). A glitch must never reach the twin: it would be rendered as a
// real push and move the haptic robot.
//
// Pipeline of one reading: reject (bad dt, NaN/Inf, absurd magnitude) -> tare accumulation or
// bias subtraction -> first-order low-pass -> radial deadband -> saturation.
#pragma once

#include <cstdint>
#include "haptictwin/errors.hpp"

#include "haptictwin/types.hpp"
#include "haptictwin/wrench_sign.hpp"

namespace haptictwin {

struct SensorConditioningParameters {
  /// What the sensor's readings mean (wrench_sign.hpp). HapticNode turns a reaction reading into
  /// the applied convention right after the device's poll, before the raw record and the tare;
  /// the conditioner itself always sees the applied convention.
  SensorReports reports = SensorReports::kApplied;
  /// Length of the bias estimation window (s); the handle must be at rest meanwhile. 0 disables
  /// the tare: the bias is zero.
  double tare_duration_s = 0.5;
  /// If, within the tare window, any force component's max - min exceeds this (N), the handle
  /// was not at rest: the tare restarts (counted).
  double tare_max_spread_N = 2.0;
  /// The same for the moment components (N m).
  double tare_max_spread_Nm = 0.2;
  /// Cutoff frequency of the first-order low-pass (Hz); 0 turns the filter off.
  double cutoff_hz = 50.0;
  /// Radial deadband on the force vector's magnitude (N): |f| <= deadband -> 0, else the
  /// magnitude is reduced by the deadband, so the output is continuous.
  double deadband_N = 0.5;
  /// Radial deadband on the moment vector's magnitude (N m).
  double deadband_Nm = 0.05;
  /// Saturation of the output force magnitude (N); the direction is kept (counted).
  double max_force_N = 150.0;
  /// Saturation of the output moment magnitude (N m).
  double max_moment_Nm = 15.0;
  /// A raw reading whose force magnitude exceeds this (N) is physically absurd: rejected.
  double reject_force_N = 1000.0;
  /// A raw reading whose moment magnitude exceeds this (N m) is rejected.
  double reject_moment_Nm = 100.0;
  /// After a rejected reading the last good output is held for at most this long (s); once the
  /// readings have been bad for longer, the output is zero (status kExpired).
  double max_hold_s = 0.02;

  /// Throws ParameterError naming the field and its value: a negative or non-finite value, a
  /// zero spread or saturation, a deadband not below its saturation, a rejection threshold not
  /// above its saturation.
  void validate(const ParameterNamer& name = {}) const;
};

enum class SensorStatus : std::uint8_t {
  kTaring,   ///< estimating the bias; the output is zero
  kOk,       ///< the output comes from the latest reading
  kHeld,     ///< the latest reading was rejected; the last good output is held
  kExpired,  ///< readings have been bad for longer than max_hold_s; the output is zero
};

/// "taring", "ok", "held", "expired".
const char* toString(SensorStatus status);

class SensorConditioner {
 public:
  /// Validates the parameters (throws ParameterError) and starts a tare (if enabled).
  explicit SensorConditioner(const SensorConditioningParameters& params);

  /// Restarts the bias estimation: status kTaring, zero bias and zero output until the window is
  /// complete. With tare_duration_s = 0 the bias is zero and the status kOk at once.
  void startTare() noexcept;

  /// Conditions one fresh reading raw_F_H = [f (N); m (N m)] at F in H; dt_s (s) is the time
  /// since the previous reading. Returns the output (also getOutput()). Never allocates or
  /// throws. A rejected reading (bad dt, not finite, absurd) enters neither tare nor filter.
  const Vector6d& update(double dt_s, const Vector6d& raw_F_H) noexcept;

  /// Back to the state after construction: counters zero, a new tare started.
  void reset() noexcept;

  SensorStatus getStatus() const { return status_; }
  /// The conditioned wrench [f (N); m (N m)] at F in H.
  const Vector6d& getOutput() const { return output_; }
  /// The bias being subtracted [f (N); m (N m)]: zero while taring or with the tare disabled.
  const Vector6d& getBias() const { return bias_; }
  /// True once a tare has completed (or the tare is disabled) and none is in progress.
  bool isTared() const { return status_ != SensorStatus::kTaring; }
  const SensorConditioningParameters& getParameters() const { return params_; }

  std::uint64_t getNumRejectedNotFinite() const { return num_not_finite_; }
  std::uint64_t getNumRejectedAbsurd() const { return num_absurd_; }
  /// Readings refused because dt_s was <= 0 or not finite (not counted as not finite/absurd).
  std::uint64_t getNumBadDt() const { return num_bad_dt_; }
  /// Cycles in which the force or the moment (or both) was saturated.
  std::uint64_t getNumSaturated() const { return num_saturated_; }
  /// Tare windows restarted because the handle moved (spread exceeded).
  std::uint64_t getNumTareRestarts() const { return num_tare_restarts_; }
  /// How long (s) the readings have been bad since the last good one after the tare; 0 when the
  /// latest reading was good. A bad dt adds the last valid dt (the loop period); before any valid
  /// dt is known it is taken as infinite, which expires the hold at once.
  double getHeldFor_s() const { return held_for_s_; }

 private:
  void restartTareWindow(const Vector6d& x) noexcept;
  void accumulateTare(double dt_s, const Vector6d& x) noexcept;
  void reject(double held_increment_s) noexcept;

  SensorConditioningParameters params_;
  SensorStatus status_ = SensorStatus::kTaring;
  Vector6d output_ = Vector6d::Zero();
  Vector6d bias_ = Vector6d::Zero();
  Vector6d filtered_ = Vector6d::Zero();
  // Tare window: running mean, component-wise extremes, duration and sample count.
  Vector6d tare_mean_ = Vector6d::Zero();
  Vector6d tare_min_ = Vector6d::Zero();
  Vector6d tare_max_ = Vector6d::Zero();
  double tare_elapsed_s_ = 0.0;
  std::uint64_t tare_samples_ = 0;
  double held_for_s_ = 0.0;
  double last_valid_dt_s_ = 0.0;  // 0: none seen yet
  std::uint64_t num_not_finite_ = 0, num_absurd_ = 0, num_bad_dt_ = 0, num_saturated_ = 0,
                num_tare_restarts_ = 0;
};

}  // namespace haptictwin
