// Exact solver for the small linear complementarity problems of the joint limits (paper eq. 19
// and 22): find x >= 0 with w = A x + b >= 0 and x_i w_i = 0, for A symmetric positive
// (semi)definite, of size m <= the number of limited joints.
//
// Method: active-set enumeration. For each candidate set S (smallest first) solve
// A_SS x_S = -b_S by Cholesky and accept the first S with x_S >= 0 and w >= 0. For a positive
// definite A the solution is unique, so the first accepted set is it. Allocation-free after
// construction; m is limited to kMaxSize (2^m candidate sets in the worst case).
#pragma once

#include <Eigen/Core>

namespace haptictwin {

class LcpSolver {
 public:
  static constexpr int kMaxSize = 16;

  /// Reserves workspace for problems up to max_size (<= kMaxSize; throws std::invalid_argument).
  explicit LcpSolver(int max_size);

  /// Solves LCP(A, b) for the top-left m x m block of A and the first m entries of b, where
  /// m = b.size(). Writes x (size m). Returns false (x = 0) when no candidate set satisfies the
  /// conditions within the tolerance (A not positive semidefinite, or m > max size).
  /// Never allocates or throws.
  bool solve(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
             Eigen::Ref<Eigen::VectorXd> x) noexcept;

  /// Complementarity residual of the last solution: max_i max(-x_i, -w_i, |x_i w_i|), in the
  /// units of b (and b^2 for the product term). 0 for an exact solution.
  double getResidual() const { return residual_; }
  /// Candidate sets tried by the last solve.
  int getNumCandidatesTried() const { return tried_; }

 private:
  int max_size_;
  Eigen::MatrixXd L_;      // Cholesky factor of A_SS
  Eigen::VectorXd y_;      // solution of A_SS x_S = -b_S
  Eigen::VectorXd w_;      // A x + b
  Eigen::VectorXi index_;  // members of S
  double residual_ = 0.0;
  int tried_ = 0;
};

}  // namespace haptictwin
