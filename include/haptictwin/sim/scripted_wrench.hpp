// Scripted operator wrench profiles for the main job (haptictwin-run) and tests: the wrench an
// operator would apply at the flange F, expressed in H, as a function of time.
#pragma once

#include <string>

#include "haptictwin/types.hpp"

namespace haptictwin {

enum class WrenchProfileKind {
  /// A smooth "tour": each force and moment component a sinusoid of its own period (force
  /// periods 5.0, 7.0, 3.3 s; moment periods 4.1, 6.3, 2.9 s; phases 0, 1, 2 rad), scaled by
  /// the amplitudes, faded in over the first 0.5 s. Periods are incommensurate, so the end
  /// effector wanders over the workspace and runs into joint limits from varying directions.
  kTour,
  /// The wrench `push`, faded in over the first 0.5 s, then constant until release_time_s:
  /// drives the arm into limits.
  kPush,
  /// No wrench at all: the twin stays at rest.
  kZero,
};

/// Parses "tour", "push" or "zero" (throws std::invalid_argument naming the value).
WrenchProfileKind parseWrenchProfileKind(const std::string& name);
const char* toString(WrenchProfileKind kind);

struct ScriptedWrench {
  WrenchProfileKind kind = WrenchProfileKind::kTour;
  /// Amplitude of each force component of the tour (N).
  double force_amplitude_N = 25.0;
  /// Amplitude of each moment component of the tour (N m).
  double moment_amplitude_Nm = 2.0;
  /// The wrench of kPush once faded in, [f (N); m (N m)] at F in H.
  Vector6d push = Vector6d::Zero();
  /// From this time on (s) the operator lets go: zero wrench. Infinity: never.
  double release_time_s = 1e300;

  /// The wrench at F in H at time t_s (s). Never allocates or throws.
  Vector6d calcWrench_F_H(double t_s) const noexcept;
};

}  // namespace haptictwin
