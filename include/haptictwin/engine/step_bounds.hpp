// What a step may do: the longest stable time step of the explicit step and the plausibility
// bound on the joint speeds, both derived from the model and the parameters (the derivations are
// in docs/twin-parameters.md). Each engine computes them once, at construction, from its own
// mass matrix and Jacobian, and guards every step with them.
#pragma once

#include <functional>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/twin_parameters.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

struct StepBounds {
  /// Safety factor on the explicit step's stability bound 2 / lambda_max(M^-1 D): at half of it
  /// (dt lambda <= 1) the fastest damped mode decays monotonically, its per-step factor
  /// 1 - dt lambda in [0, 1), instead of ringing at the step rate; the factor 2 also covers the
  /// configurations between the samples and the Coriolis terms the linear bound leaves out.
  static constexpr double kStableTimeStepMargin = 0.5;
  /// Safety factor on the energy bound of |qd| (see max_speed).
  static constexpr double kSpeedSafetyFactor = 10.0;
  /// Configurations sampled within the limits besides the default configuration.
  static constexpr int kNumSamples = 64;

  /// kStableTimeStepMargin * min over the sampled q of 2 / lambda_max(M(q)^-1 D(q)) (s), with
  /// D = d_joint I + J^T diag(d_cart_p I3, d_cart_theta I3) J; infinite without damping.
  double stable_dt_s = 0.0;
  /// The fastest mode at the configuration that sets stable_dt_s: the joint with its largest
  /// component, and the damping parameter that contributes most to it ("d_joint",
  /// "d_cart_p_Nspm" or "d_cart_theta_Nmsprad"); for messages.
  int limiting_joint = 0;
  const char* limiting_damping = "d_joint";

  /// Largest |J^T w| (N m or N) over the samples for |f| <= max_force_N, |m| <= max_moment_Nm.
  double max_joint_torque = 0.0;
  /// Plausibility bound on the Euclidean norm of qd (rad/s or m/s, mixed as qd is): above
  /// max_joint_torque / d_joint the kinetic energy cannot grow, so |qd| stays below
  /// sqrt(max lambda_max(M) / min lambda_min(M)) times that; kSpeedSafetyFactor times this.
  /// Infinite when d_joint = 0 (only finiteness is then checked).
  double max_speed = 0.0;
};

/// An engine's own mass matrix M(q) (n x n) and Jacobian of E J(q) (6 x n) at q.
using MassAndJacobianAt =
    std::function<void(const Eigen::VectorXd& q, Eigen::MatrixXd& M, Jacobian& J)>;

/// Computes the bounds from an engine's M and J (`at`) at the model's default configuration and
/// kNumSamples deterministic configurations within the limits (continuous joints in [-pi, pi]).
/// Not real-time. Throws ModelError naming the sample when M or J is not finite or M is not
/// positive definite there (a model whose magnitudes overflow).
StepBounds calcStepBounds(const RobotModel& model, const TwinParameters& params,
                          const MassAndJacobianAt& at);

}  // namespace haptictwin
