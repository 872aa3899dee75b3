#include "haptictwin/engine/lcp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace haptictwin {

LcpSolver::LcpSolver(int max_size) : max_size_(max_size) {
  if (max_size < 0 || max_size > kMaxSize) {
    throw std::invalid_argument("LcpSolver: size " + std::to_string(max_size) + " outside [0, " +
                                std::to_string(kMaxSize) + "]");
  }
  L_.resize(max_size, max_size);
  y_.resize(max_size);
  w_.resize(max_size);
  index_.resize(max_size);
}

namespace {

// In-place Cholesky of the k x k matrix A(S, S) into L (lower); false when not positive definite.
bool choleskySubset(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::VectorXi& S, int k,
                    Eigen::MatrixXd& L, double scale) {
  for (int c = 0; c < k; ++c) {
    double d = A(S[c], S[c]);
    for (int j = 0; j < c; ++j) d -= L(c, j) * L(c, j);
    if (!(d > 1e-14 * scale)) return false;
    L(c, c) = std::sqrt(d);
    for (int r = c + 1; r < k; ++r) {
      double v = A(S[r], S[c]);
      for (int j = 0; j < c; ++j) v -= L(r, j) * L(c, j);
      L(r, c) = v / L(c, c);
    }
  }
  return true;
}

int popcount(unsigned v) {
  int n = 0;
  for (; v; v &= v - 1) ++n;
  return n;
}

}  // namespace

bool LcpSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& A,
                      const Eigen::Ref<const Eigen::VectorXd>& b,
                      Eigen::Ref<Eigen::VectorXd> x) noexcept {
  const int m = static_cast<int>(b.size());
  x.setZero();
  residual_ = 0.0;
  tried_ = 0;
  if (m == 0) return true;
  if (m > max_size_) return false;
  double scale = 0.0;
  for (int i = 0; i < m; ++i) scale = std::max(scale, std::abs(A(i, i)));
  if (!(scale > 0.0)) scale = 1.0;
  const double b_scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  const double tol = 1e-11 * b_scale;  // feasibility slack for rounding only

  // Candidate sets by increasing size: the empty set first (all contacts separate).
  for (int size = 0; size <= m; ++size) {
    for (unsigned mask = 0; mask < (1u << m); ++mask) {
      if (popcount(mask) != size) continue;
      ++tried_;
      int k = 0;
      for (int i = 0; i < m; ++i) {
        if (mask & (1u << i)) index_[k++] = i;
      }
      if (k > 0) {
        if (!choleskySubset(A, index_, k, L_, scale)) continue;
        // Forward and back substitution for A_SS y = -b_S.
        for (int r = 0; r < k; ++r) {
          double v = -b[index_[r]];
          for (int j = 0; j < r; ++j) v -= L_(r, j) * y_[j];
          y_[r] = v / L_(r, r);
        }
        for (int r = k - 1; r >= 0; --r) {
          double v = y_[r];
          for (int j = r + 1; j < k; ++j) v -= L_(j, r) * y_[j];
          y_[r] = v / L_(r, r);
        }
        bool nonnegative = true;
        for (int r = 0; r < k; ++r) nonnegative = nonnegative && y_[r] >= -tol;
        if (!nonnegative) continue;
      }
      // w = A x + b over all contacts, with x supported on S.
      bool feasible = true;
      for (int i = 0; i < m && feasible; ++i) {
        if (mask & (1u << i)) continue;
        double v = b[i];
        for (int r = 0; r < k; ++r) v += A(i, index_[r]) * y_[r];
        feasible = v >= -tol;
      }
      if (!feasible) continue;
      for (int r = 0; r < k; ++r) x[index_[r]] = std::max(0.0, y_[r]);
      // Residual of the accepted solution.
      for (int i = 0; i < m; ++i) {
        double v = b[i];
        for (int j = 0; j < m; ++j) v += A(i, j) * x[j];
        w_[i] = v;
        residual_ = std::max({residual_, -x[i], -v, std::abs(x[i] * v)});
      }
      return true;
    }
  }
  return false;
}

}  // namespace haptictwin
