#include "haptictwin/twin_parameters.hpp"

#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) {
    throw ParameterError(std::string("twin parameter ") + name + " = " + std::to_string(value) +
                         ": must be " + rule);
  }
}

}  // namespace

void TwinParameters::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(positive(m_main_kg), "m_main_kg", m_main_kg, "positive and finite");
  require(positive(I_main_kgm2), "I_main_kgm2", I_main_kgm2, "positive and finite");
  require(positive(m_other_kg), "m_other_kg", m_other_kg, "positive and finite");
  require(positive(I_other_kgm2), "I_other_kgm2", I_other_kgm2, "positive and finite");
  require(nonNegative(d_joint), "d_joint", d_joint, "non-negative and finite");
  require(nonNegative(d_cart_p_Nspm), "d_cart_p_Nspm", d_cart_p_Nspm, "non-negative and finite");
  require(nonNegative(d_cart_theta_Nmsprad), "d_cart_theta_Nmsprad", d_cart_theta_Nmsprad,
          "non-negative and finite");
  require(positive(max_force_N), "max_force_N", max_force_N, "positive and finite");
  require(positive(max_moment_Nm), "max_moment_Nm", max_moment_Nm, "positive and finite");
  require(positive(max_dt_s), "max_dt_s", max_dt_s, "positive and finite");
  require(positive(limit_contact_tolerance) && limit_contact_tolerance < 1e-3,
          "limit_contact_tolerance", limit_contact_tolerance, "in (0, 1e-3)");
}

}  // namespace haptictwin
