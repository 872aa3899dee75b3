#include "haptictwin/sim/simulated_haptic_robot.hpp"

#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/sim/rotation_math.hpp"
#include "haptictwin/util/step_count.hpp"

namespace haptictwin {

void HapticRobotParameters::validate() const {
  auto fail = [](const std::string& what) { throw ParameterError("haptic robot: " + what); };
  if (!(natural_frequency_hz > 0.0) || !std::isfinite(natural_frequency_hz)) {
    fail("natural frequency must be > 0 Hz");
  }
  if (!(damping_ratio >= 0.0) || !std::isfinite(damping_ratio)) fail("damping ratio must be >= 0");
  if (!(transport_delay_ms >= 0.0) || transport_delay_ms > kMaxTransportDelay_ms) {
    fail("transport delay must be in [0, " +
         std::to_string(static_cast<int>(kMaxTransportDelay_ms)) + "] ms");
  }
  if (!(noise_force_N >= 0.0) || !(noise_moment_Nm >= 0.0)) fail("noise must be >= 0");
  if (!bias.allFinite()) fail("bias must be finite");
}

SimulatedHapticRobot::SimulatedHapticRobot(const HapticRobotParameters& params,
                                           double control_period_s,
                                           const Eigen::Isometry3d& X_HF_start)
    : params_(params), dt_(control_period_s), X_HF_(X_HF_start), rng_(params.seed) {
  params_.validate();
  if (!(dt_ > 0.0)) throw ParameterError("haptic robot: control period must be > 0 s");
  // The setpoint received now acts `delay` cycles later; slots hold the pending setpoints.
  std::size_t delay_cycles = 0;
  try {
    delay_cycles =
        countSteps(params_.transport_delay_ms * 1e-3, dt_, "haptic robot: transport delay");
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
  delay_line_.assign(delay_cycles + 1, X_HF_start);
}

void SimulatedHapticRobot::step(const Eigen::Isometry3d& X_HF_setpoint) noexcept {
  delay_line_[delay_head_] = X_HF_setpoint;
  delay_head_ = (delay_head_ + 1) % delay_line_.size();
  const Eigen::Isometry3d& target = delay_line_[delay_head_];  // the oldest pending setpoint

  const double wn = 2.0 * M_PI * params_.natural_frequency_hz;
  const double k = wn * wn, d = 2.0 * params_.damping_ratio * wn;
  // Position and orientation errors, expressed in H.
  const Eigen::Vector3d e_p = target.translation() - X_HF_.translation();
  const Eigen::Vector3d e_r = calcRotationVector(target.linear() * X_HF_.linear().transpose());
  // Semi-implicit Euler on each axis: stable for wn * dt well below 1 (0.06 at 10 Hz, 1 kHz).
  velocity_.head<3>() += dt_ * (k * e_p - d * velocity_.head<3>());
  velocity_.tail<3>() += dt_ * (k * e_r - d * velocity_.tail<3>());
  X_HF_.translation() += dt_ * velocity_.head<3>();
  X_HF_.linear() = calcRotationMatrix(dt_ * velocity_.tail<3>()) * X_HF_.linear();
}

Vector6d SimulatedHapticRobot::measure(const Vector6d& wrench_F_H) noexcept {
  Vector6d m = wrench_F_H + params_.bias;
  for (int i = 0; i < 6; ++i) {
    m[i] += (i < 3 ? params_.noise_force_N : params_.noise_moment_Nm) * gauss_(rng_);
  }
  return m;
}

}  // namespace haptictwin
