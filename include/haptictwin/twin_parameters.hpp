// Physical parameters of the digital twin (paper IV-B). Defaults are the paper's values.
#pragma once

#include "haptictwin/errors.hpp"

namespace haptictwin {

struct TwinParameters {
  /// Artificial mass at the end effector E (kg).
  double m_main_kg = 30.0;
  /// Artificial rotational inertia at E, isotropic, about E (kg m^2).
  double I_main_kgm2 = 0.03;
  /// Artificial mass of every other moving body, at its body frame origin (kg).
  double m_other_kg = 6.0;
  /// Artificial rotational inertia of every other moving body, isotropic, about its body frame
  /// origin (kg m^2).
  double I_other_kgm2 = 6.0e-3;

  /// Viscous joint friction d_jnt, eq. 9: tau = d_jnt * qd. Units N m s/rad for revolute joints
  /// and N s/m for prismatic joints (the paper writes N m s).
  double d_joint = 0.8;
  /// Isotropic translational Cartesian friction at E, eq. 10 (N s/m).
  double d_cart_p_Nspm = 17.0;
  /// Isotropic rotational Cartesian friction at E, eq. 10 (N m s/rad).
  double d_cart_theta_Nmsprad = 1.5;

  /// Input plausibility: a measured force whose magnitude exceeds this (N) is rejected as absurd
  /// (the step applies zero wrench instead and counts the rejection).
  double max_force_N = 2000.0;
  /// Input plausibility for the measured moment magnitude (N m).
  double max_moment_Nm = 300.0;
  /// Longest accepted control period (s); a step with dt outside (0, max_dt_s] is refused, and so
  /// is one beyond the model's stable time step (Twin::getMaxTimeStep(), StepBounds).
  double max_dt_s = 0.1;

  /// Distance (rad or m) within which a joint counts as touching its limit. Also the Simbody
  /// stepper's constraint tolerance: with Simbody's default (1e-3) a joint approaching a stop is
  /// treated as touching up to 1e-3 away and parks short of it.
  double limit_contact_tolerance = 1e-10;

  /// Throws ParameterError naming the first parameter that is negative, zero where it must be
  /// positive, or not finite; `name` names it (default: the field, "m_main_kg"; the apps: the
  /// option, "--m-main").
  void validate(const ParameterNamer& name = {}) const;
};

}  // namespace haptictwin
