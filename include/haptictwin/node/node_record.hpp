// One recorded cycle of the real-time node: a fixed-size record the loop hands to the writer
// thread through a lock-free ring (SpscRing<NodeRecord>).
#pragma once

#include <array>
#include <cstdint>

#include "haptictwin/io/pose_columns.hpp"
#include "haptictwin/node/haptic_device.hpp"

namespace haptictwin {

struct NodeRecord {
  static constexpr int kMaxJoints = DeviceCommand::kMaxJoints;
  std::uint64_t cycle = 0;      ///< node cycle index since the loop started
  std::uint64_t twin_step = 0;  ///< index of this twin step (1 for the first)
  double wall_time_s = 0.0;     ///< since the loop started (s)
  double twin_time_s = 0.0;     ///< twin time after the step (s)
  std::array<double, kMaxJoints> q{}, qd{};
  std::array<std::int8_t, kMaxJoints> limit{};
  std::array<double, 7> X_RE{}, X_HF_setpoint{}, X_HF_sent{}, X_HF_actual{};  ///< p (m), quat wxyz
  /// Both in the applied convention (wrench_sign.hpp), whatever the sensor reports [N; N m]:
  std::array<double, 6> wrench_F_H{};  ///< conditioned: what the twin received
  std::array<double, 6> raw_F_H{};     ///< the device's raw reading, before tare and filtering
  std::uint8_t step_status = 0, node_state = 0, sensor_status = 0;
  /// The engine's ContactReport after the step (docs/contact.md): contacts (-), deepest
  /// penetration (m), total normal force (N); zero without a scene.
  std::int32_t contact_count = 0;
  double contact_max_penetration_m = 0.0, contact_normal_force_N = 0.0;
};

/// p (m) and quaternion w, x, y, z of a pose, as recorded.
inline void storePose(const Eigen::Isometry3d& X, std::array<double, 7>& out) noexcept {
  storePose(X, out.data());
}

}  // namespace haptictwin
