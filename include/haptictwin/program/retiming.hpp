// Retiming a program to its joints' limits: only the segments that exceed a limit are slowed
// (their durations multiplied by a factor >= 1), nothing else changes, and the waypoints, hence
// the path in joint space, are kept bit for bit (docs/program.md, "Retiming").
#pragma once

#include <cstddef>
#include <vector>

#include "haptictwin/program/joint_limits.hpp"
#include "haptictwin/program/joint_program.hpp"

namespace haptictwin {

struct RetimedProgram {
  JointProgram program;                ///< the same waypoints, new times
  std::vector<double> segment_factor;  ///< new / old duration per segment, >= 1 (1: unchanged)
  double duration_before_s = 0.0, duration_after_s = 0.0;
  std::size_t velocity_segments = 0;    ///< segments slowed for a velocity limit
  std::size_t acceleration_passes = 0;  ///< sweeps of the acceleration pass until none exceeds
};

/// Most sweeps of the acceleration pass before it gives up (std::runtime_error naming the point
/// and joint that still exceeds; never a program above a limit).
inline constexpr std::size_t kMaxAccelerationPasses = 10000;

/// Velocity: a segment whose worst joint runs at r = |v| / max_velocity > 1 gets its duration
/// made ceil(r * T) ns (so that joint is at its limit, to 1 ns, and none is above); every other
/// segment keeps its duration exactly. Acceleration (joints with a limit): a point above its
/// limit by r = |a| / max_acceleration > 1 has both adjacent segments slowed by sqrt(r) (which
/// divides its acceleration by r), repeated until no point exceeds. Slowing only lowers
/// velocities, so the velocity limits stay met. The result satisfies checkProgramLimits() with
/// no count above 0 (checked before returning; a failure throws std::logic_error).
RetimedProgram retimeProgram(const JointProgram& program,
                             const std::vector<ProgramJointLimit>& limits);

}  // namespace haptictwin
