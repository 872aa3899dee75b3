#include "haptictwin/program/joint_program.hpp"

#include <cmath>
#include <stdexcept>

#include "haptictwin/io/number_text.hpp"
#include "haptictwin/program/waypoint_reduction.hpp"

namespace haptictwin {

JointProgram makeJointProgram(const JointSamples& samples, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
    throw std::invalid_argument("waypoint tolerance " + shortestText(tolerance) +
                                " (rad or m) is not a finite number >= 0");
  }
  if (samples.numRows() < 2 || samples.q.size() != samples.numRows() * samples.numJoints()) {
    throw std::invalid_argument(samples.source + ": a program needs at least 2 rows of q");
  }
  const std::size_t n = samples.numJoints();
  JointProgram p;
  p.joint_names = samples.joint_names;
  const double t0 = samples.time_s.front();
  for (std::size_t row : reduceWaypoints(samples.time_s, samples.q, n, tolerance)) {
    const double t = samples.time_s[row] - t0;  // both finite and >= 0: no overflow
    if (!(t <= kMaxProgramDuration_s)) {
      throw std::runtime_error(samples.source + ":" + std::to_string(samples.line[row]) +
                               ": time_s " + shortestText(samples.time_s[row]) + " s is " +
                               shortestText(t) + " s after the first row (line " +
                               std::to_string(samples.line.front()) + "), above the longest " +
                               "program, " + shortestText(kMaxProgramDuration_s) + " s");
    }
    const std::int64_t ns = std::llround(t * 1e9);  // |t * 1e9| <= 1e15: in range
    if (!p.time_ns.empty() && ns <= p.time_ns.back()) {
      throw std::runtime_error(
          samples.source + ":" + std::to_string(samples.line[row]) +
          ": waypoints less than 1 ns apart (line " + std::to_string(p.source_line.back()) +
          " at " + shortestText(p.source_time_s.back()) + " s, this line at " +
          shortestText(samples.time_s[row]) + " s): a program's times are whole nanoseconds");
    }
    p.time_ns.push_back(ns);
    p.q.insert(p.q.end(), samples.q.begin() + static_cast<std::ptrdiff_t>(row * n),
               samples.q.begin() + static_cast<std::ptrdiff_t>((row + 1) * n));
    p.source_time_s.push_back(samples.time_s[row]);
    p.source_line.push_back(samples.line[row]);
  }
  return p;
}

}  // namespace haptictwin
