#include "haptictwin/twin_parameters.hpp"

#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {
void TwinParameters::validate(const ParameterNamer& name) const {
  auto require = [&](bool ok, const char* field, double value, const char* unit, const char* rule) {
    if (!ok) {
      throw ParameterError((name ? "" : "twin parameter ") +
                           describeParameter(name, field, value, unit) + ": must be " + rule);
    }
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const char* kPositive = "positive and finite";
  const char* kNonNegative = "non-negative and finite";
  require(positive(m_main_kg), "m_main_kg", m_main_kg, "kg", kPositive);
  require(positive(I_main_kgm2), "I_main_kgm2", I_main_kgm2, "kg m^2", kPositive);
  require(positive(m_other_kg), "m_other_kg", m_other_kg, "kg", kPositive);
  require(positive(I_other_kgm2), "I_other_kgm2", I_other_kgm2, "kg m^2", kPositive);
  require(nonNegative(d_joint), "d_joint", d_joint, "N m s/rad", kNonNegative);
  require(nonNegative(d_cart_p_Nspm), "d_cart_p_Nspm", d_cart_p_Nspm, "N s/m", kNonNegative);
  require(nonNegative(d_cart_theta_Nmsprad), "d_cart_theta_Nmsprad", d_cart_theta_Nmsprad,
          "N m s/rad", kNonNegative);
  require(positive(max_force_N), "max_force_N", max_force_N, "N", kPositive);
  require(positive(max_moment_Nm), "max_moment_Nm", max_moment_Nm, "N m", kPositive);
  require(positive(max_dt_s), "max_dt_s", max_dt_s, "s", kPositive);
  require(positive(limit_contact_tolerance) && limit_contact_tolerance < 1e-3,
          "limit_contact_tolerance", limit_contact_tolerance, "rad or m", "in (0, 1e-3)");
}

}  // namespace haptictwin
