#include "haptictwin/engine/step_bounds.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

// Deterministic configurations within the limits: the raw output of std::mt19937 is fixed by the
// standard (unlike its distributions), so every platform samples the same q.
Eigen::VectorXd sampleConfiguration(const RobotModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.getNumJoints());
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    const double u = (static_cast<double>(rng()) + 0.5) / 4294967296.0;  // in (0, 1)
    const double lo = j.getSampleLower(), hi = j.getSampleUpper();
    q[i] = lo + u * (hi - lo);
  }
  return q;
}

double largestSingularValue(const Eigen::Matrix<double, 3, Eigen::Dynamic>& A) {
  const Eigen::Matrix3d AAt = A * A.transpose();
  return std::sqrt(
      std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(AAt, Eigen::EigenvaluesOnly)
                        .eigenvalues()[2]));
}

// Area of a closed triangle mesh (m^2).
double meshArea(const CollisionMesh& mesh) {
  double area = 0.0;
  for (const std::array<int, 3>& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(f[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<size_t>(f[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<size_t>(f[2])];
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

}  // namespace

const char* contactOptionOf(const char* field) {
  const std::string f = field ? field : "";
  if (f == "stiffness_Npm3") return "--contact-stiffness";
  if (f == "dissipation_spm") return "--contact-dissipation";
  if (f == "transition_velocity_mps") return "--contact-transition-velocity";
  if (f == "mu_viscous_spm") return "--contact-mu-viscous";
  return "";
}

void addContactStepBounds(const RobotModel& model, const TwinParameters& p,
                          const ContactModel& contact, const PointJacobiansAt& at, StepBounds& b) {
  const int n = model.getNumJoints();
  const ContactParameters& c = contact.params;
  // Per moving body: half the area of its surfaces (m^2) and the centre of their vertices (m,
  // in C_i), where the effective mass is taken.
  std::vector<double> half_area(static_cast<size_t>(n), 0.0);
  std::vector<Eigen::Vector3d> p_B(static_cast<size_t>(n), Eigen::Vector3d::Zero());
  std::vector<double> weight(static_cast<size_t>(n), 0.0);
  for (const CollisionShape& shape : contact.twin_shapes) {
    if (shape.body < 0 || shape.body >= n) continue;
    const auto i = static_cast<size_t>(shape.body);
    half_area[i] += 0.5 * meshArea(shape.mesh);
    for (const Eigen::Vector3d& v : shape.mesh.vertices) {
      p_B[i] += shape.X_BS * v;
      weight[i] += 1.0;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (weight[static_cast<size_t>(i)] > 0.0)
      p_B[static_cast<size_t>(i)] /= weight[static_cast<size_t>(i)];
  }

  // Per body and configuration, with m its effective mass and K = k A its stiffest patch:
  // semi-explicit Euler on m x'' = -K x - D x' is stable iff a + 2 b < 4 and b < 2
  // (a = K dt^2 / m, b = D dt / m). Our force generator caps its Hunt-Crossley damping and its
  // friction slope per body at b <= kContactDampingBudget each (ContactSystem), so the stiffness
  // alone bounds dt: a < 4 - 2 budget, dt_n = sqrt((4 - 2 budget) m / K). Self-contact is
  // Simbody's elastic foundation, uncapped: with --self-collision the damping D = c F and the
  // friction slope 1.875 mu_s F / v_t at F = max_force_N are bounded as well (dt_n with D, and
  // dt_t = 2 m / D_t). Viscous friction (mu_v F) is never capped.
  const double F = p.max_force_N;
  const double budget = StepBounds::kContactDampingBudget;
  const double D_n = c.self_collision ? c.dissipation_spm * F : 0.0;
  const double D_t = c.self_collision ? 1.875 * c.mu_static * F / c.transition_velocity_mps : 0.0;
  const double D_v = c.mu_viscous_spm * F;
  const double inf = std::numeric_limits<double>::infinity();
  b.contact_body_mass_kg.assign(static_cast<size_t>(n), inf);
  double best = inf;
  int best_body = 0;
  const char* best_field = nullptr;
  std::mt19937 rng(13);
  for (int k = 0; k <= StepBounds::kNumSamples; ++k) {
    const Eigen::VectorXd q =
        k == 0 ? model.getDefaultConfiguration() : sampleConfiguration(model, rng);
    Eigen::MatrixXd M;
    std::vector<Eigen::MatrixXd> J;
    at(q, p_B, M, J);
    const Eigen::MatrixXd M_inv = M.inverse();
    for (int i = 0; i < n; ++i) {
      const double A = half_area[static_cast<size_t>(i)];
      if (!(A > 0.0)) continue;
      const Eigen::MatrixXd& Ji = J[static_cast<size_t>(i)];
      const Eigen::Matrix3d G = Ji * M_inv * Ji.transpose();
      const double lambda =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(G, Eigen::EigenvaluesOnly)
              .eigenvalues()[2];
      if (!(lambda > 0.0)) continue;
      const double m = 1.0 / lambda;
      double& m_i = b.contact_body_mass_kg[static_cast<size_t>(i)];
      m_i = std::min(m_i, m);
      const double K = c.stiffness_Npm3 * A;
      const double dt_n = D_n > 0.0 ? (std::sqrt(D_n * D_n + 4.0 * K * m) - D_n) / K
                                    : std::sqrt((4.0 - 2.0 * budget) * m / K);
      const double dt_t = D_t > 0.0 ? 2.0 * m / D_t : inf;
      const double dt_v = D_v > 0.0 ? 2.0 * m / D_v : inf;
      const double dt = std::min({dt_n, dt_t, dt_v});
      if (!(dt < best)) continue;
      best = dt;
      best_body = i;
      b.contact_effective_mass_kg = m;
      best_field = dt == dt_v                            ? "mu_viscous_spm"
                   : dt == dt_t                          ? "transition_velocity_mps"
                   : K * dt_n * dt_n >= 2.0 * D_n * dt_n ? "stiffness_Npm3"
                                                         : "dissipation_spm";
    }
  }
  b.contact_stable_dt_s = StepBounds::kStableTimeStepMargin * best;
  b.limiting_contact = nullptr;
  if (b.contact_stable_dt_s < b.stable_dt_s) {
    b.stable_dt_s = b.contact_stable_dt_s;
    b.limiting_contact = best_field;
    b.limiting_joint = best_body;
    const std::string f = best_field;
    b.limiting_contact_value = f == "stiffness_Npm3"    ? c.stiffness_Npm3
                               : f == "dissipation_spm" ? c.dissipation_spm
                               : f == "mu_viscous_spm"  ? c.mu_viscous_spm
                                                        : c.transition_velocity_mps;
  }
}

StepBounds calcStepBounds(const RobotModel& model, const TwinParameters& p,
                          const MassAndJacobianAt& at) {
  const int n = model.getNumJoints();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 6, 1> d_cart;
  d_cart << p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_theta_Nmsprad,
      p.d_cart_theta_Nmsprad, p.d_cart_theta_Nmsprad;

  StepBounds b;
  double min_bound = inf, max_eig_M = 0.0, min_eig_M = inf;
  std::mt19937 rng(13);
  for (int k = 0; k <= StepBounds::kNumSamples; ++k) {
    const Eigen::VectorXd q =
        k == 0 ? model.getDefaultConfiguration() : sampleConfiguration(model, rng);
    Eigen::MatrixXd M;
    Jacobian J;
    at(q, M, J);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_M(M, Eigen::EigenvaluesOnly);
    if (!M.allFinite() || !J.allFinite() || eig_M.info() != Eigen::Success ||
        !(eig_M.eigenvalues()[0] > 0.0)) {
      throw ModelError(shownPath(model.getSource()) +
                       ": the mass matrix or the Jacobian of E is not finite "
                       "or not positive definite at a configuration within the limits (sample " +
                       std::to_string(k) + "); check the model's lengths and scale");
    }
    min_eig_M = std::min(min_eig_M, eig_M.eigenvalues()[0]);
    max_eig_M = std::max(max_eig_M, eig_M.eigenvalues()[n - 1]);
    b.max_joint_torque =
        std::max(b.max_joint_torque, largestSingularValue(J.topRows<3>()) * p.max_force_N +
                                         largestSingularValue(J.bottomRows<3>()) * p.max_moment_Nm);

    // Explicit Euler on M qdd = -D qd is stable iff dt < 2 / lambda_max(M^-1 D); the generalized
    // problem D v = lambda M v has the same eigenvalues, all real and >= 0.
    const Eigen::MatrixXd D =
        p.d_joint * Eigen::MatrixXd::Identity(n, n) + J.transpose() * d_cart.asDiagonal() * J;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(D, M);
    const double lambda_max = eig.eigenvalues()[n - 1];
    if (!(lambda_max > 0.0) || 2.0 / lambda_max >= min_bound) continue;
    min_bound = 2.0 / lambda_max;
    // Which joint and which damping term the fastest mode is about, for messages.
    const Eigen::VectorXd v = eig.eigenvectors().col(n - 1);
    v.cwiseAbs().maxCoeff(&b.limiting_joint);
    const Vector6d Jv = J * v;
    const double by_joint = p.d_joint * v.squaredNorm();
    const double by_p = p.d_cart_p_Nspm * Jv.head<3>().squaredNorm();
    const double by_theta = p.d_cart_theta_Nmsprad * Jv.tail<3>().squaredNorm();
    b.limiting_damping = by_joint >= std::max(by_p, by_theta) ? "d_joint"
                         : by_p >= by_theta                   ? "d_cart_p_Nspm"
                                                              : "d_cart_theta_Nmsprad";
  }
  b.stable_dt_s = StepBounds::kStableTimeStepMargin * min_bound;
  b.max_speed = p.d_joint > 0.0 ? StepBounds::kSpeedSafetyFactor * b.max_joint_torque / p.d_joint *
                                      std::sqrt(max_eig_M / min_eig_M)
                                : inf;
  return b;
}

}  // namespace haptictwin
