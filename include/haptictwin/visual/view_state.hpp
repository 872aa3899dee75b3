// One frame of what the views show: the twin's joint state, its end effector, the wrench the
// operator applies there and which bodies touch the scene. Fixed size, so a real-time loop can
// publish it through a TripleBuffer.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "haptictwin/twin.hpp"

namespace haptictwin {

struct ViewState {
  static constexpr int kMaxJoints = 16;
  double t_s = 0.0;  ///< twin time (s)
  int num_joints = 0;
  std::array<double, kMaxJoints> q{}, qd{};     ///< rad or m, rad/s or m/s
  std::array<std::int8_t, kMaxJoints> limit{};  ///< LimitState per joint
  std::array<double, 7> X_RE{};                 ///< p (m), quat w, x, y, z
  std::array<double, 6> wrench_E_R{};           ///< [f (N); m (N m)] at E in R
  /// ContactReport::bodies_in_contact of the step: bit b + 1 set while body b (-1 the base's
  /// own shapes, 0..n-1 the moving bodies) is in contact (the scene sets none), so bit k is the
  /// k-th entry of the JSON's "bodies".
  std::uint32_t bodies_in_contact = 0;
  char state[16] = "simulation";  ///< what the app is doing ("rendering", ...)
};

/// Fills `view` from the twin after a step, with `state` (at most 15 characters). Never
/// allocates or throws.
void fillViewState(const Twin& twin, const char* state, ViewState& view) noexcept;

/// The JSON message of docs/visual.md: t, state, q, qd, limit, bodies (X_R,body per body, the
/// base first), X_RE, wrench_E_R, bodies_in_contact (a number, the bits above); compact, a NaN or
/// infinity as null. Allocates: the viewer thread's, not the loop's.
std::string toViewJson(const RobotModel& model, const ViewState& view);

}  // namespace haptictwin
