// A robot program: joint-space waypoints with their times, executed by linear interpolation in
// joint space between them (what ros2_controllers' joint trajectory controller does with
// position-only points). The path is the polyline through the waypoints; retiming changes only
// the times. Times are integer nanoseconds, as builtin_interfaces/Duration carries them, so the
// CSV, the YAML and the DDS message hold the same times and the checks are made on those.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "haptictwin/program/joint_samples.hpp"

namespace haptictwin {

/// A joint's velocity over a segment (rad/s or m/s): its step dq (rad or m) over its duration
/// (ns). The one formula of JointProgram::segmentVelocity and of the retiming's pass.
inline double segmentVelocityOver(double dq, std::int64_t duration_ns) {
  return dq / (static_cast<double>(duration_ns) * 1e-9);
}

/// A joint's acceleration at a point (rad/s^2 or m/s^2): the velocity step from v_before to
/// v_after (rad/s or m/s) over the mean of the adjacent durations (ns; 0 for none at an end).
/// The one formula of JointProgram::pointAcceleration and of the retiming's pass.
inline double pointAccelerationOver(double v_before, double v_after, std::int64_t before_ns,
                                    std::int64_t after_ns) {
  return (v_after - v_before) /
         (0.5 * (static_cast<double>(before_ns) + static_cast<double>(after_ns)) * 1e-9);
}

struct JointProgram {
  std::vector<std::string> joint_names;  ///< chain order (URDF names)
  std::vector<std::int64_t> time_ns;  ///< ns from the program's start, time_ns[0] = 0, increasing
  std::vector<double> q;              ///< rad or m: q[point * numJoints() + joint]
  std::vector<double> source_time_s;  ///< s: the time of each waypoint in the recording
  std::vector<std::uint64_t> source_line;  ///< the recording's line of each waypoint

  std::size_t numJoints() const { return joint_names.size(); }
  std::size_t numPoints() const { return time_ns.size(); }
  std::size_t numSegments() const { return time_ns.empty() ? 0 : time_ns.size() - 1; }
  double at(std::size_t point, std::size_t joint) const { return q[point * numJoints() + joint]; }
  /// Duration of segment k (from point k to k + 1), s.
  double segmentDuration_s(std::size_t k) const {
    return static_cast<double>(time_ns[k + 1] - time_ns[k]) * 1e-9;
  }
  /// Velocity of joint j on segment k (rad/s or m/s): constant along the segment. The one
  /// definition that the check, the retiming and the plot use.
  double segmentVelocity(std::size_t k, std::size_t j) const {
    return segmentVelocityOver(at(k + 1, j) - at(k, j), time_ns[k + 1] - time_ns[k]);
  }
  /// Acceleration of joint j at point k (rad/s^2 or m/s^2): the velocity step there over the mean
  /// of the two adjacent durations, i.e. a parabolic blend over the adjacent half-segments. The
  /// program starts and ends at rest: before point 0 and after the last point the velocity is 0
  /// and the missing duration is 0.
  double pointAcceleration(std::size_t k, std::size_t j) const {
    const double v_before = k == 0 ? 0.0 : segmentVelocity(k - 1, j);
    const double v_after = k + 1 >= numPoints() ? 0.0 : segmentVelocity(k, j);
    const std::int64_t before_ns = k == 0 ? 0 : time_ns[k] - time_ns[k - 1];
    const std::int64_t after_ns = k + 1 >= numPoints() ? 0 : time_ns[k + 1] - time_ns[k];
    return pointAccelerationOver(v_before, v_after, before_ns, after_ns);
  }
  /// Time of point k from the program's start, s: its ns as a double. The one conversion the
  /// CSV's time_s and the plot use.
  double time_s(std::size_t k) const { return static_cast<double>(time_ns[k]) * 1e-9; }
  double duration_s() const { return time_ns.empty() ? 0.0 : time_ns.back() * 1e-9; }
};

/// Longest program (s): the recording's span, and a retimed program's duration, are refused
/// above it, so every time in ns (<= 1e15) and every sum of durations fits an int64 (9.2e18)
/// with a wide margin. 1e6 s is 11.6 days; a session CSV holds at most 2 h at 1 kHz.
inline constexpr double kMaxProgramDuration_s = 1e6;

/// The waypoints of `samples` within `tolerance` (rad or m, >= 0; waypoint_reduction.hpp), as a
/// program with the recording's times (rounded to ns, the first at 0: a recording that does not
/// start at 0 s is shifted). Throws std::runtime_error naming both lines when two kept rows are
/// less than 1 ns apart, and names the line of a row more than kMaxProgramDuration_s after the
/// first. std::invalid_argument for a tolerance that is negative or not finite.
JointProgram makeJointProgram(const JointSamples& samples, double tolerance);

}  // namespace haptictwin
