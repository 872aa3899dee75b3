#include "haptictwin/contact/contact_parameters.hpp"

#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {

void ContactParameters::validate(const ParameterNamer& name) const {
  auto fail = [&](const char* field, double value, const char* unit, const std::string& rule) {
    throw ParameterError((name ? "" : "contact parameter ") +
                         describeParameter(name, field, value, unit) + ": must be " + rule);
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const char* kPositive = "positive and finite";
  const char* kNonNegative = "non-negative and finite";
  if (!positive(stiffness_Npm3)) fail("stiffness_Npm3", stiffness_Npm3, "N/m^3", kPositive);
  if (!nonNegative(dissipation_spm)) fail("dissipation_spm", dissipation_spm, "s/m", kNonNegative);
  if (!nonNegative(mu_static)) fail("mu_static", mu_static, "", kNonNegative);
  if (!nonNegative(mu_dynamic)) fail("mu_dynamic", mu_dynamic, "", kNonNegative);
  if (!nonNegative(mu_viscous_spm)) fail("mu_viscous_spm", mu_viscous_spm, "s/m", kNonNegative);
  if (mu_dynamic > mu_static) {
    // Simbody's ContactMaterial requires mu_dynamic <= mu_static: sliding never holds harder
    // than sticking.
    fail("mu_dynamic", mu_dynamic, "",
         "at most " + describeParameter(name, "mu_static", mu_static, "") +
             " (sliding friction cannot exceed static friction)");
  }
  if (!positive(transition_velocity_mps)) {
    fail("transition_velocity_mps", transition_velocity_mps, "m/s", kPositive);
  }
  if (!positive(mesh_resolution_m)) {
    fail("mesh_resolution_m", mesh_resolution_m, "m", kPositive);
  }
}

}  // namespace haptictwin
