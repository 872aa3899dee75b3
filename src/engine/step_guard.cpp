#include "step_guard.hpp"

#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/util/invariant.hpp"

namespace haptictwin::detail {

StepGuard::StepGuard(int n, double max_speed)
    : max_speed_(max_speed), q_(Eigen::VectorXd::Zero(n)), qd_(Eigen::VectorXd::Zero(n)) {}

void StepGuard::save(const KahanClock& clock, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::Isometry3d& X_RE) noexcept {
  HAPTICTWIN_INVARIANT(q.size() == q_.size() && qd.size() == qd_.size(),
                       "the step guard's copies are sized for another number of joints");
  clock_ = clock;
  q_ = q;
  qd_ = qd;
  X_RE_ = X_RE;
}

bool StepGuard::accepts(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                        const Eigen::Isometry3d& X_RE) const noexcept {
  // allFinite() first: the norm of a non-finite qd is NaN or Inf and compares false anyway,
  // but q and the pose need the explicit test.
  return q.allFinite() && qd.allFinite() && X_RE.matrix().allFinite() && qd.norm() <= max_speed_;
}

void StepGuard::restore(KahanClock& clock, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                        Eigen::Isometry3d& X_RE) noexcept {
  HAPTICTWIN_INVARIANT(q.size() == q_.size() && qd.size() == qd_.size(),
                       "the step guard's copies are sized for another number of joints");
  clock = clock_;
  q = q_;
  qd = qd_;
  X_RE = X_RE_;
  ++num_failed_;
}

void StepGuard::checkStartSpeed(const Eigen::VectorXd& qd) const {
  if (qd.norm() > max_speed_) {
    throw ConfigurationError("start speed |qd| = " + std::to_string(qd.norm()) +
                             " exceeds the plausibility bound " + std::to_string(max_speed_) +
                             " (rad/s or m/s; docs/twin-parameters.md)");
  }
}

}  // namespace haptictwin::detail
