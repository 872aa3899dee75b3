#include "damped_ik.hpp"

#include <utility>

namespace haptictwin::peer {
namespace {

// [p_goal - p; rotation vector of R_goal R^T] (m; rad), both in R.
Vector6d poseError(const Eigen::Isometry3d& goal, const Eigen::Isometry3d& X) {
  Vector6d e;
  e.head<3>() = goal.translation() - X.translation();
  const Eigen::AngleAxisd aa(goal.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

constexpr double kDamping = 1e-3;     // lambda: bounds the step near singular poses
constexpr double kFdStep = 1e-7;      // rad: the finite-difference Jacobian's step
constexpr double kConverged = 1e-12;  // m and rad: stop iterating below this

}  // namespace

DampedIk::DampedIk(const RobotModel& model, Eigen::VectorXd q_start)
    : model_(model), q_(std::move(q_start)), J_(6, model.getNumJoints()) {}

IkResult DampedIk::solve(const Eigen::Isometry3d& X_RE_goal, int max_iterations) {
  IkResult r;
  Eigen::Isometry3d X = model_.calcX_RE(q_);
  Vector6d e = poseError(X_RE_goal, X);
  const int n = model_.getNumJoints();
  while (e.norm() > kConverged && r.iterations < max_iterations) {
    for (int j = 0; j < n; ++j) {  // J's column j: how X moves per rad of joint j
      Eigen::VectorXd q = q_;
      q[j] += kFdStep;
      J_.col(j) = poseError(model_.calcX_RE(q), X) / kFdStep;
    }
    const Eigen::Matrix<double, 6, 6> A =
        J_ * J_.transpose() + kDamping * kDamping * Eigen::Matrix<double, 6, 6>::Identity();
    q_ += J_.transpose() * A.ldlt().solve(e);
    X = model_.calcX_RE(q_);
    e = poseError(X_RE_goal, X);
    ++r.iterations;
  }
  r.residual_m = e.head<3>().norm();
  r.residual_rad = e.tail<3>().norm();
  return r;
}

}  // namespace haptictwin::peer
