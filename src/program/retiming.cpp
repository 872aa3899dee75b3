#include "haptictwin/program/retiming.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "haptictwin/io/number_text.hpp"
#include "haptictwin/program/limit_check.hpp"

namespace haptictwin {
namespace {

constexpr double kMaxProgramDuration_ns = kMaxProgramDuration_s * 1e9;
// Most 1 ns steps added to a segment whose velocity rounding leaves it above its limit: the
// ceil() estimate is off by far less than 1 ns, so one step is the most ever needed.
constexpr int kMaxVelocityNudges = 8;

// The program's times from its segment durations (ns; their sum is bounded by the caller).
void setDurations(JointProgram& p, const std::vector<std::int64_t>& duration_ns) {
  for (std::size_t k = 0; k < duration_ns.size(); ++k) {
    p.time_ns[k + 1] = p.time_ns[k] + duration_ns[k];
  }
}

std::string where(const JointProgram& p, std::size_t point) {
  return "line " + std::to_string(p.source_line[point]) + " (" +
         shortestText(p.source_time_s[point]) + " s)";
}

// `duration` ns scaled to `wanted` ns (a double >= duration), refused when the program would
// exceed kMaxProgramDuration_s; `total` is the program's duration, updated.
std::int64_t grow(std::int64_t duration, double wanted, std::int64_t& total,
                  const std::string& why) {
  const double ns = std::max(std::ceil(wanted), static_cast<double>(duration) + 1.0);
  if (!(ns - static_cast<double>(duration) + static_cast<double>(total) <=
        kMaxProgramDuration_ns)) {
    throw std::runtime_error("retiming for " + why + " would make the program longer than " +
                             shortestText(kMaxProgramDuration_s) + " s");
  }
  const auto grown = static_cast<std::int64_t>(ns);  // <= 1e15: in range
  total += grown - duration;
  return grown;
}

}  // namespace

RetimedProgram retimeProgram(const JointProgram& program,
                             const std::vector<ProgramJointLimit>& limits) {
  checkProgramLimits(program, limits);  // refuses limits that do not fit the program
  RetimedProgram r;
  r.program = program;
  JointProgram& p = r.program;
  const std::size_t segments = p.numSegments();
  std::vector<std::int64_t> duration(segments);
  for (std::size_t k = 0; k < segments; ++k) duration[k] = p.time_ns[k + 1] - p.time_ns[k];
  std::int64_t total = p.time_ns.empty() ? 0 : p.time_ns.back() - p.time_ns.front();
  auto limitText = [&](std::size_t j, const char* what, double value, const char* unit) {
    return "joint " + p.joint_names[j] + " (" + what + " limit " + shortestText(value) + " " +
           unit + ")";
  };

  // Velocity: each segment to the duration its worst joint needs, ceil(|dq| / vmax) ns.
  std::vector<bool> slowed(segments, false);
  for (std::size_t k = 0; k < segments; ++k) {
    for (std::size_t j = 0; j < p.numJoints(); ++j) {
      const double vmax = limits[j].max_velocity;
      if (!(std::abs(p.segmentVelocity(k, j)) > vmax)) continue;
      const double wanted = std::abs(p.at(k + 1, j) - p.at(k, j)) / vmax * 1e9;
      if (wanted <= static_cast<double>(duration[k])) continue;  // rounding: nudged below
      duration[k] = grow(
          duration[k], wanted, total,
          limitText(j, "velocity", vmax, "rad/s or m/s") + " on the segment from " + where(p, k));
      slowed[k] = true;
    }
  }
  // The check's own arithmetic decides: a segment still 1 ulp above gets 1 ns more.
  for (int nudge = 0;; ++nudge) {
    setDurations(p, duration);
    bool any = false;
    for (std::size_t k = 0; k < segments; ++k) {
      for (std::size_t j = 0; j < p.numJoints(); ++j) {
        if (std::abs(p.segmentVelocity(k, j)) > limits[j].max_velocity) {
          duration[k] = grow(duration[k], 0.0, total,
                             limitText(j, "velocity", limits[j].max_velocity, "rad/s or m/s"));
          slowed[k] = any = true;
          break;
        }
      }
    }
    if (!any) break;
    if (nudge == kMaxVelocityNudges) {
      throw std::logic_error("retimeProgram: velocity rounding not settled after " +
                             std::to_string(kMaxVelocityNudges) + " ns");
    }
  }
  r.velocity_segments = static_cast<std::size_t>(std::count(slowed.begin(), slowed.end(), true));

  // Acceleration: both segments next to a point above its limit by r slowed by sqrt(r), all
  // points of a sweep from the same times (a segment between two such points takes the larger
  // factor), until a sweep finds none.
  std::vector<double> factor(segments);
  for (;;) {
    std::fill(factor.begin(), factor.end(), 1.0);
    std::size_t worst_point = 0, worst_joint = 0;
    double worst = 1.0;
    for (std::size_t k = 0; k < p.numPoints() && segments > 0; ++k) {
      for (std::size_t j = 0; j < p.numJoints(); ++j) {
        const double amax = limits[j].max_acceleration;
        if (!(amax > 0.0)) continue;
        const double ratio = std::abs(p.pointAcceleration(k, j)) / amax;
        if (!(ratio > 1.0)) continue;
        const double f = std::sqrt(ratio);
        if (k > 0) factor[k - 1] = std::max(factor[k - 1], f);
        if (k < segments) factor[k] = std::max(factor[k], f);
        if (ratio > worst) {
          worst = ratio;
          worst_point = k;
          worst_joint = j;
        }
      }
    }
    if (worst == 1.0) break;
    const std::string why = limitText(worst_joint, "acceleration",
                                      limits[worst_joint].max_acceleration, "rad/s^2 or m/s^2") +
                            " at " + where(p, worst_point);
    if (r.acceleration_passes == kMaxAccelerationPasses) {
      throw std::runtime_error("retiming for " + why + ": still above the limit (by " +
                               shortestText(worst) + "x) after " +
                               std::to_string(kMaxAccelerationPasses) + " passes");
    }
    ++r.acceleration_passes;
    for (std::size_t k = 0; k < segments; ++k) {
      if (factor[k] > 1.0) {
        duration[k] = grow(duration[k], static_cast<double>(duration[k]) * factor[k], total, why);
      }
    }
    setDurations(p, duration);
  }

  r.segment_factor.resize(segments);
  for (std::size_t k = 0; k < segments; ++k) {
    r.segment_factor[k] = static_cast<double>(duration[k]) /
                          static_cast<double>(program.time_ns[k + 1] - program.time_ns[k]);
  }
  r.duration_before_s = program.duration_s();
  r.duration_after_s = p.duration_s();
  if (!withinLimits(checkProgramLimits(p, limits))) {
    throw std::logic_error("retimeProgram: the retimed program is above a limit");
  }
  return r;
}

}  // namespace haptictwin
