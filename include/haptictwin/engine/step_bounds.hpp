// What a step may do: the longest stable time step of the explicit step and the plausibility
// bound on the joint speeds, both derived from the model and the parameters (the derivations are
// in docs/twin-parameters.md). Each engine computes them once, at construction, from its own
// mass matrix and Jacobian, and guards every step with them.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "haptictwin/contact/contact_model.hpp"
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
  /// The most the contact's Hunt-Crossley damping and, separately, its friction slope may add
  /// to b = D dt / m of a body of effective mass m (dimensionless): our force generator caps
  /// both per step at this (docs/contact.md, "Stable by construction"); semi-explicit Euler
  /// needs b < 2 and a + 2 b < 4.
  static constexpr double kContactDampingBudget = 0.5;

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

  /// With a ContactModel (addContactStepBounds): kStableTimeStepMargin times the longest step at
  /// which the explicit step stays stable against the contact (docs/contact.md, "Limits of the
  /// model"), s; infinite without contact. stable_dt_s is the smaller of both.
  double contact_stable_dt_s = std::numeric_limits<double>::infinity();
  /// When the contact sets stable_dt_s: the ContactParameters field that limits it most
  /// ("stiffness_Npm3", "dissipation_spm" or "transition_velocity_mps"; null when the damping
  /// sets it), the body (limiting_joint is that body's joint) and its effective mass (kg).
  const char* limiting_contact = nullptr;
  double limiting_contact_value = 0.0;  ///< that field's value (N/m^3, s/m or m/s)
  double contact_effective_mass_kg = 0.0;
  /// Per moving body (base to tip): its smallest effective mass at the centre of its collision
  /// shapes over the sampled configurations (kg); infinite for a body without shapes. The
  /// contact's force generator caps its damping and friction slope against it.
  std::vector<double> contact_body_mass_kg;
};

/// The app option of a ContactParameters field named by StepBounds::limiting_contact
/// ("--contact-stiffness", "--contact-dissipation", "--contact-transition-velocity",
/// "--contact-mu-viscous").
const char* contactOptionOf(const char* field);

/// An engine's own mass matrix M(q) (n x n) and Jacobian of E J(q) (6 x n) at q.
using MassAndJacobianAt =
    std::function<void(const Eigen::VectorXd& q, Eigen::MatrixXd& M, Jacobian& J)>;

/// Computes the bounds from an engine's M and J (`at`) at the model's default configuration and
/// kNumSamples deterministic configurations within the limits (continuous joints in [-pi, pi]).
/// Not real-time. Throws ModelError naming the sample when M or J is not finite or M is not
/// positive definite there (a model whose magnitudes overflow).
StepBounds calcStepBounds(const RobotModel& model, const TwinParameters& params,
                          const MassAndJacobianAt& at);

/// An engine's M(q) (n x n) and, per moving body i, the translational Jacobian (3 x n) of the
/// point `p_B[i]` (m, body frame C_i) at q.
using PointJacobiansAt =
    std::function<void(const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& p_B,
                       Eigen::MatrixXd& M, std::vector<Eigen::MatrixXd>& J)>;

/// Folds the contact into `bounds` (docs/contact.md, "Limits of the model"): per moving body with
/// shapes, the stiffest patch it can present, k times half the total area of its surfaces (no
/// plane projection of a closed surface exceeds that), against its effective mass at the centre
/// of its shapes (1 / lambda_max(J M^-1 J^T), the smallest over directions and the configurations
/// calcStepBounds samples); the damping and friction are capped at run time
/// (kContactDampingBudget), except self-contact's (Simbody's law: c max_force_N and 1.875 mu_static
/// max_force_N / transition velocity are bounded then) and viscous friction (mu_viscous
/// max_force_N). Sets contact_body_mass_kg, contact_stable_dt_s, and stable_dt_s with
/// limiting_contact and limiting_joint when it is the smaller. Not real-time.
void addContactStepBounds(const RobotModel& model, const TwinParameters& params,
                          const ContactModel& contact, const PointJacobiansAt& at,
                          StepBounds& bounds);

}  // namespace haptictwin
