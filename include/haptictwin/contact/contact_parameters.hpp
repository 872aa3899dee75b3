// The contact law's parameters (docs/contact.md derives the defaults for a stiff, stable feel at
// 1 kHz with the default artificial masses).
#pragma once

#include "haptictwin/errors.hpp"

namespace haptictwin {

struct ContactParameters {
  /// Elastic-foundation stiffness: contact pressure per metre of penetration (N/m^3 = Pa/m). A
  /// flat face of area A pressed in by d carries k A d.
  double stiffness_Npm3 = 2.0e7;
  /// Hunt-Crossley dissipation c (s/m): the pressure is k d (1 + c ddot), never negative (Simbody's
  /// elastic foundation, CompliantContactSubsystem.cpp: fC = fK c odot; the 1.5 factor belongs
  /// to its Hertz law, which we do not use).
  double dissipation_spm = 30.0;
  /// Coulomb friction coefficients (dimensionless): static (the most tangential force per normal
  /// force that holds), dynamic (sliding); viscous friction (s/m) per normal force.
  double mu_static = 0.5;
  double mu_dynamic = 0.4;
  double mu_viscous_spm = 0.0;
  /// Slip speed (m/s) below which friction grows smoothly from zero to mu_static: Simbody's
  /// regularised Coulomb law; a push below mu_static N creeps at less than this speed (or less
  /// than the engine's cap for a light body at a large force: docs/contact.md).
  double transition_velocity_mps = 0.01;
  /// Longest triangle edge of the contact meshes (m) in R: the scene's and the scaled twin's.
  double mesh_resolution_m = 0.005;
  /// Contact between the twin's own bodies (bodies two or more joints apart). Off by default.
  bool self_collision = false;

  /// Throws ParameterError naming the first parameter (through `name`, as ParameterNamer) that is
  /// not finite, not positive where it must be (stiffness, resolution, transition velocity), is
  /// negative, or mu_dynamic > mu_static.
  void validate(const ParameterNamer& name = {}) const;
};

}  // namespace haptictwin
