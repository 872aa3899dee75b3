#include "haptictwin/node/tracking_path.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"

namespace haptictwin {

TrackingPath::TrackingPath(std::size_t num_poses) {
  if (num_poses < 1 || num_poses > kMaxTrackingPathPoses) {
    throw ParameterError("tracking path of " + std::to_string(num_poses) +
                         " poses: must be in [1, " + std::to_string(kMaxTrackingPathPoses) +
                         "] (rate_hz * max_tracking_lag_s + 1)");
  }
  poses_.resize(num_poses, Pose{Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
}

void TrackingPath::reset(const Eigen::Isometry3d& X_HF) noexcept {
  size_ = 0;
  next_ = 0;
  push(X_HF);
}

void TrackingPath::push(const Eigen::Isometry3d& X_HF_sent) noexcept {
  Pose& p = poses_[next_];
  p.p_HF = X_HF_sent.translation();
  p.q_HF = Eigen::Quaterniond(X_HF_sent.linear());
  next_ = next_ + 1 == poses_.size() ? 0 : next_ + 1;
  if (size_ < poses_.size()) ++size_;
}

bool TrackingPath::isNear(const Eigen::Isometry3d& X_HF, double bound_m,
                          double bound_rad) const noexcept {
  const Eigen::Vector3d p = X_HF.translation();
  const Eigen::Quaterniond q(X_HF.linear());
  const double bound2 = bound_m * bound_m;
  // The relative rotation's angle is 2 acos(|q_s . q|) for unit quaternions: within bound_rad
  // (<= pi) when |q_s . q| >= cos(bound_rad / 2), without a trigonometric call per pose.
  const double min_dot = std::cos(0.5 * std::min(bound_rad, M_PI));
  // NaN compares false: a non-finite pose is near nothing.
  for (std::size_t k = 0; k < size_; ++k) {
    const Pose& s = poses_[k];
    if ((p - s.p_HF).squaredNorm() <= bound2 && std::abs(s.q_HF.dot(q)) >= min_dot) return true;
  }
  return false;
}

}  // namespace haptictwin
