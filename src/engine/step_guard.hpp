// The per-step guard both engines share: a step whose q, qd or pose of E is not finite, or whose
// speed |qd| exceeds the plausibility bound (StepBounds::max_speed), is a failed step. The
// engine then puts back the state from before the step, from copies sized once, and counts it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "kahan_clock.hpp"

namespace haptictwin::detail {

class StepGuard {
 public:
  /// Sizes the copies for n joints; max_speed (rad/s or m/s, Euclidean norm of qd) may be
  /// infinite. Not real-time.
  StepGuard(int n, double max_speed);

  /// Keeps the clock, q, qd and the pose X_RE from before a step. Never allocates (the sizes
  /// are those of construction).
  void save(const KahanClock& clock, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
            const Eigen::Isometry3d& X_RE) noexcept;

  /// Whether the state after a step is finite and plausible.
  bool accepts(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
               const Eigen::Isometry3d& X_RE) const noexcept;

  /// Writes the saved state back and counts one failed step. Never allocates.
  void restore(KahanClock& clock, Eigen::VectorXd& q, Eigen::VectorXd& qd,
               Eigen::Isometry3d& X_RE) noexcept;

  /// Throws ConfigurationError when a start speed is beyond the bound (a set-up call).
  void checkStartSpeed(const Eigen::VectorXd& qd) const;

  std::uint64_t getNumFailedSteps() const { return num_failed_; }

 private:
  double max_speed_;
  KahanClock clock_;
  Eigen::VectorXd q_, qd_;
  Eigen::Isometry3d X_RE_ = Eigen::Isometry3d::Identity();
  std::uint64_t num_failed_ = 0;
};

}  // namespace haptictwin::detail
