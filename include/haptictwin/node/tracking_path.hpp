// The setpoints the node sent during the last max_tracking_lag_s (NodeParameters). A robot
// trails its setpoint by its tracking lag (transport, control, its own dynamics), so the node's
// pose-jump check asks whether the actual flange pose lies near ANY pose of this recent path,
// not near the last setpoint alone: lag does not count, only leaving the recent path does.
#pragma once

#include <cstddef>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

/// The most poses a TrackingPath holds (rate_hz * max_tracking_lag_s + 1): 4.1 s of lag at
/// 1 kHz. Bounds the memory (64 bytes an aligned pose: 262 KB) and the per-sample check (one
/// distance and one dot product per pose, only on a fresh sample: 8.6 us for a full path,
/// docs/node.md).
inline constexpr std::size_t kMaxTrackingPathPoses = 4096;

class TrackingPath {
 public:
  /// Holds the newest `num_poses` setpoints, num_poses in [1, kMaxTrackingPathPoses] (else
  /// ParameterError naming it). Allocates here, never afterwards.
  explicit TrackingPath(std::size_t num_poses);

  /// Forgets the path: it is only X_HF (m) from now on (where a ramp starts).
  void reset(const Eigen::Isometry3d& X_HF) noexcept;
  /// Appends the setpoint sent this cycle, X_HF_sent (m), dropping the oldest when full.
  void push(const Eigen::Isometry3d& X_HF_sent) noexcept;
  /// True when X_HF is within bound_m (m, translation) and bound_rad (rad, the relative
  /// rotation's angle) of one pose of the path. False for a non-finite X_HF.
  bool isNear(const Eigen::Isometry3d& X_HF, double bound_m, double bound_rad) const noexcept;

  std::size_t getSize() const noexcept { return size_; }
  std::size_t getCapacity() const noexcept { return poses_.size(); }

 private:
  struct Pose {
    Eigen::Vector3d p_HF;     // m
    Eigen::Quaterniond q_HF;  // unit
  };
  std::vector<Pose> poses_;  // a ring: the newest at next_ - 1
  std::size_t next_ = 0, size_ = 0;
};

}  // namespace haptictwin
