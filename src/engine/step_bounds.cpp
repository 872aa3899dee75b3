#include "haptictwin/engine/step_bounds.hpp"

#include <Eigen/Eigenvalues>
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
    const double lo = j.hasPositionLimits() ? j.lower : -M_PI;
    const double hi = j.hasPositionLimits() ? j.upper : M_PI;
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

}  // namespace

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
