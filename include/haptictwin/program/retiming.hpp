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

  /// How many segments retiming slowed: those whose segment_factor is not exactly 1 (the
  /// report's "retimed" line and the sidecar's segments_retimed).
  std::size_t numRetimedSegments() const {
    std::size_t n = 0;
    for (const double f : segment_factor) n += f != 1.0;
    return n;
  }
};

/// Most sweeps of the acceleration pass before it gives up (std::runtime_error naming the point
/// and joint that still exceeds; never a program above a limit). Measured: at most 18 sweeps on
/// the four built-in robots' replays of the recorded 10 s session, every row kept or reduced at
/// 1e-3, limits 1, 5 and 30 rad/s^2 on every joint (docs/program.md, "Retiming").
inline constexpr std::size_t kMaxAccelerationPasses = 10000;

/// Sweeps of the acceleration pass that compute every point from the same times before sweeps
/// that apply each fix at once, alternating forward and backward. On the 24 cases above, 16
/// gave the same durations as 64; alternating sweeps alone gave programs up to 60 % longer
/// (a fix applied at once is the first of many that a slower fix next door would have made
/// unnecessary).
inline constexpr std::size_t kJacobiSweeps = 16;

/// Relative margin below the acceleration limit that a fix aims at (a point ends at about
/// 1 - 2e-6 of its limit). A guard: with two-sided fixes only, two neighbouring points at their
/// limits re-raised each other by parts per billion for 10000 sweeps on a SCARA replay
/// (tests/data/scara_replay_waypoints.csv); the one-sided fix avoids that there, the margin
/// keeps it from recurring where two-sided fixes are chosen.
inline constexpr double kAccelerationSlack = 1e-6;

/// Velocity: a segment whose worst joint runs at r = |v| / max_velocity > 1 gets its duration
/// made ceil(r * T) ns (so that joint is at its limit, to 1 ns, and none is above); every other
/// segment keeps its duration exactly. Acceleration (joints with a limit): a point above its
/// limit by r = |a| / max_acceleration > 1 is fixed by the one of two that adds less time: both
/// adjacent segments slowed by sqrt(r) (1 + kAccelerationSlack), which divides its acceleration
/// by r (1 + slack)^2; or only the segment on which its worst joint is faster, made the shortest
/// whole ns at which the point is at 1 / (1 + slack)^2 of its limits (a ramp is fixed on its
/// fast side: slowing the slow side would make it steeper). In sweeps until none exceeds:
/// kJacobiSweeps from the same times, then alternating forward and backward sweeps applying each
/// fix at once. Slowing only lowers
/// velocities, so the velocity limits stay met. The result satisfies checkProgramLimits() with
/// no count above 0 (checked before returning; a failure throws std::logic_error).
RetimedProgram retimeProgram(const JointProgram& program,
                             const std::vector<ProgramJointLimit>& limits);

}  // namespace haptictwin
