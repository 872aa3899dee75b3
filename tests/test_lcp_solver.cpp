// The exact LCP solver of the reference engine on its own: known solutions, degenerate and
// infeasible cases, random positive definite problems against an independent projected
// Gauss-Seidel solution, and no allocation.
#include <gtest/gtest.h>

#include <random>

#include "haptictwin/engine/lcp_solver.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

Eigen::VectorXd solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, bool expect_ok = true) {
  LcpSolver lcp(static_cast<int>(b.size()));
  Eigen::VectorXd x(b.size());
  EXPECT_EQ(lcp.solve(A, b, x), expect_ok);
  if (expect_ok) {
    EXPECT_LT(lcp.getResidual(), 1e-12);
  }
  return x;
}

TEST(LcpSolver, OneDimensional) {
  Eigen::MatrixXd A(1, 1);
  A << 2.0;
  EXPECT_DOUBLE_EQ(solve(A, Eigen::VectorXd::Constant(1, -4.0))[0], 2.0);  // pressing: x = 2
  EXPECT_DOUBLE_EQ(solve(A, Eigen::VectorXd::Constant(1, 3.0))[0], 0.0);   // separating
}

TEST(LcpSolver, TwoDimensionalHandSolved) {
  Eigen::MatrixXd A(2, 2);
  A << 2, 1, 1, 2;
  Eigen::VectorXd b(2);
  b << -1, 1;  // only contact 0 active: x0 = 0.5, w1 = 1.5
  EXPECT_TRUE(solve(A, b).isApprox(Eigen::Vector2d(0.5, 0.0)));
  b << -3, -3;  // both active: [2 1; 1 2] x = [3 3] -> x = (1, 1)
  EXPECT_TRUE(solve(A, b).isApprox(Eigen::Vector2d(1.0, 1.0)));
  b << -1, -4;  // only contact 1: x1 = 2, w0 = 2 - 1 = 1 (contact 0 alone would give w1 < 0)
  EXPECT_TRUE(solve(A, b).isApprox(Eigen::Vector2d(0.0, 2.0)));
}

TEST(LcpSolver, DegenerateCases) {
  Eigen::MatrixXd A(2, 2);
  A << 1, 1, 1, 1;  // two copies of one constraint: PSD, many solutions with x0 + x1 = 1
  const Eigen::VectorXd x = solve(A, Eigen::Vector2d(-1, -1));
  EXPECT_NEAR(x.sum(), 1.0, 1e-15);
  EXPECT_TRUE(solve(Eigen::Matrix2d::Identity(), Eigen::Vector2d(0, 0)).isZero());  // grazing
  Eigen::MatrixXd empty(0, 0);
  EXPECT_EQ(solve(empty, Eigen::VectorXd(0)).size(), 0);
}

TEST(LcpSolver, InfeasibleAndTooLargeAreReported) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 1);
  solve(A, Eigen::VectorXd::Constant(1, -1.0), false);  // 0 x - 1 >= 0 has no solution
  LcpSolver small(2);
  Eigen::VectorXd x(3);
  EXPECT_FALSE(small.solve(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-1, -1, -1), x));
  EXPECT_THROW(LcpSolver(LcpSolver::kMaxSize + 1), std::invalid_argument);
}

// Independent check: projected Gauss-Seidel to convergence on an SPD problem.
Eigen::VectorXd pgs(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  for (int it = 0; it < 200000; ++it) {
    for (int i = 0; i < b.size(); ++i) {
      const double r = b[i] + A.row(i).dot(x) - A(i, i) * x[i];
      x[i] = std::max(0.0, -r / A(i, i));
    }
  }
  return x;
}

TEST(LcpSolver, RandomPositiveDefiniteProblemsMatchProjectedGaussSeidel) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 200; ++trial) {
    const int m = 1 + trial % 7;
    Eigen::MatrixXd M(m, m);
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < m; ++c) M(r, c) = n(rng);
    const Eigen::MatrixXd A = M * M.transpose() + 0.5 * Eigen::MatrixXd::Identity(m, m);
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) b[i] = n(rng);
    const Eigen::VectorXd x = solve(A, b);
    const Eigen::VectorXd w = A * x + b;
    EXPECT_GE(x.minCoeff(), 0.0);
    EXPECT_GE(w.minCoeff(), -1e-12);
    EXPECT_LT(x.cwiseProduct(w).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((x - pgs(A, b)).norm(), 1e-9 * (1 + x.norm())) << "m " << m;
  }
}

TEST(LcpSolver, SolvingAllocatesNothing) {
  LcpSolver lcp(7);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(7, 7) * 2;
  Eigen::VectorXd b = -Eigen::VectorXd::LinSpaced(7, -3, 3);
  Eigen::VectorXd x(7);
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(lcp.solve(A, b, x));
  EXPECT_EQ(getAllocationCount() - before, 0u);
}

}  // namespace
}  // namespace haptictwin
