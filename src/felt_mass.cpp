#include "haptictwin/felt_mass.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace haptictwin {

FeltMass calcFeltMass(const Eigen::MatrixXd& H, const Jacobian& J) {
  const Eigen::Index n = H.rows();
  if (H.cols() != n || J.cols() != n || n == 0) {
    throw std::invalid_argument("calcFeltMass: H is " + std::to_string(H.rows()) + " x " +
                                std::to_string(H.cols()) + " and J 6 x " +
                                std::to_string(J.cols()) + ": need n x n and 6 x n, n > 0");
  }
  if (!H.allFinite() || !J.allFinite()) {
    throw std::invalid_argument("calcFeltMass: the mass matrix or the Jacobian is not finite");
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("calcFeltMass: the mass matrix is not positive definite");
  }
  const Eigen::Matrix<double, 3, Eigen::Dynamic> J_v = J.topRows<3>();
  // A = J_v H^-1 J_v^T (1/kg), symmetric positive semi-definite: the acceleration of E per unit
  // force at E, the inverse of Lambda_v.
  Eigen::Matrix3d A = J_v * llt.solve(J_v.transpose());
  A = 0.5 * (A + A.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  const Eigen::Vector3d a = eig.eigenvalues();  // ascending
  const Eigen::Matrix3d& V = eig.eigenvectors();
  FeltMass m;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(a[2] > 0.0)) {  // E cannot move at all (every column of J_v zero)
    m.bounded = false;
    m.min_kg = m.max_kg = kInf;
    m.Lambda_v_R.setConstant(kInf);
    m.along_R_kg.setConstant(kInf);
    return m;
  }
  const double zero = FeltMass::kSingularRatio * a[2];
  Eigen::Vector3d inv_a;
  for (int k = 0; k < 3; ++k) inv_a[k] = a[k] > zero ? 1.0 / a[k] : 0.0;
  m.min_kg = inv_a[2];
  m.max_kg = a[0] > zero ? inv_a[0] : kInf;
  m.bounded = a[0] > zero;
  m.Lambda_v_R = V * inv_a.asDiagonal() * V.transpose();  // finite part
  if (!m.bounded) {
    // Directions with a component along a null direction of A need an unbounded force.
    for (int k = 0; k < 3; ++k) {
      if (a[k] > zero) continue;
      for (int i = 0; i < 3; ++i) {
        // A component at rounding level (eigenvectors are accurate to about epsilon here, the
        // gap being of the order of the largest eigenvalue): the axis is reachable.
        if (std::abs(V(i, k)) <= FeltMass::kSingularRatio) continue;
        m.Lambda_v_R.row(i).setConstant(kInf);
        m.Lambda_v_R.col(i).setConstant(kInf);
      }
    }
  }
  // Effective mass along each axis u: 1 / (u^T A u), unbounded where E cannot move along u.
  for (int i = 0; i < 3; ++i) m.along_R_kg[i] = A(i, i) > zero ? 1.0 / A(i, i) : kInf;
  return m;
}

FeltMass calcFeltMass(const Engine& engine) {
  return calcFeltMass(engine.calcMassMatrix(), engine.calcJacobian());
}

}  // namespace haptictwin
