#include "haptictwin/program/retiming.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "haptictwin/io/number_text.hpp"
#include "haptictwin/program/limit_check.hpp"

namespace haptictwin {
namespace {

constexpr double kMaxProgramDuration_ns = kMaxProgramDuration_s * 1e9;
// Most 1 ns steps added to a segment whose velocity rounding leaves it above its limit: the
// ceil() estimate is off by far less than 1 ns, so one step is the most ever needed.
constexpr int kMaxVelocityNudges = 8;
// Most 1 ns steps past a rounded root of the one-sided acceleration fix (its error is far
// below 1 ns for durations up to the program's bound).
constexpr std::int64_t kMaxRootNudges = 4;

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

  // Acceleration (docs/program.md, "Retiming"). A point above its limit by r is fixed by the
  // cheaper (less time added) of: both adjacent segments slowed by sqrt(r) (1 + slack), or only
  // the segment on which its worst joint is faster slowed until the point is within (a ramp
  // up or down is fixed on its fast side, which slowing the slow side would make steeper). The
  // first kJacobiSweeps sweeps compute every point from the same times (a segment that two
  // points slow takes the larger duration); then sweeps alternate forward and backward, each fix
  // applied at once, so that a slowing propagates along the program within one sweep.
  const double target = 1.0 / ((1.0 + kAccelerationSlack) * (1.0 + kAccelerationSlack));
  // The worst |a| / amax at point k with these adjacent durations (ns; 0: none, at an end).
  auto ratioAt = [&](std::size_t k, std::int64_t before, std::int64_t after, std::size_t* joint) {
    double worst = 0.0;
    for (std::size_t j = 0; j < p.numJoints(); ++j) {
      const double amax = limits[j].max_acceleration;
      if (!(amax > 0.0)) continue;
      const double v_before =
          k == 0 ? 0.0 : segmentVelocityOver(p.at(k, j) - p.at(k - 1, j), before);
      const double v_after =
          k >= segments ? 0.0 : segmentVelocityOver(p.at(k + 1, j) - p.at(k, j), after);
      const double ratio = std::abs(pointAccelerationOver(v_before, v_after, before, after)) / amax;
      if (ratio > worst) {
        worst = ratio;
        *joint = j;
      }
    }
    return worst;
  };
  auto accelerationWhy = [&](std::size_t k, std::size_t j) {
    return limitText(j, "acceleration", limits[j].max_acceleration, "rad/s^2 or m/s^2") + " at " +
           where(p, k);
  };
  // The smallest duration (ns) of segment `side` of point k, the other kept, at which the point
  // is at or below target; 0 when there is none within the program's bound. With D the side's
  // duration (s), dq its step, v and T the other side's velocity and duration, each joint needs
  // |dq - v D| <= a (D^2 + T D) / 2: two quadratics in D, each failing only strictly between its
  // real roots. The smallest D above the current one outside every such interval, rounded up
  // to whole ns and confirmed with the check's own arithmetic.
  auto oneSided = [&](std::size_t k, std::size_t side) -> std::int64_t {
    const std::size_t other = side == k ? k - 1 : k;
    const double T = static_cast<double>(duration[other]) * 1e-9;
    std::vector<std::pair<double, double>> gaps;  // s: open intervals where some joint fails
    for (std::size_t j = 0; j < p.numJoints(); ++j) {
      const double a = limits[j].max_acceleration * target;
      if (!(a > 0.0)) continue;
      const double dq = p.at(side + 1, j) - p.at(side, j);
      const double v = segmentVelocityOver(p.at(other + 1, j) - p.at(other, j), duration[other]);
      for (const double sign : {1.0, -1.0}) {  // a/2 D^2 + (a T/2 + sign v) D - sign dq >= 0
        const double c2 = 0.5 * a, c1 = 0.5 * a * T + sign * v, c0 = -sign * dq;
        const double disc = c1 * c1 - 4.0 * c2 * c0;
        if (!(disc > 0.0)) continue;
        const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
        const double r1 = q / c2, r2 = q != 0.0 ? c0 / q : r1;
        gaps.emplace_back(std::min(r1, r2), std::max(r1, r2));
      }
    }
    double d = static_cast<double>(duration[side] + 1) * 1e-9;
    for (bool moved = true; moved;) {
      moved = false;
      for (const auto& g : gaps) {
        if (g.first < d && d < g.second) {
          d = g.second;
          moved = true;
        }
      }
    }
    const double ns = std::ceil(d * 1e9);
    if (!(ns <= kMaxProgramDuration_ns - static_cast<double>(total - duration[side]))) return 0;
    std::size_t j = 0;
    for (auto n = static_cast<std::int64_t>(ns), last = n + kMaxRootNudges; n <= last; ++n) {
      const double ratio =
          side == k ? ratioAt(k, duration[k - 1], n, &j) : ratioAt(k, n, duration[k], &j);
      if (ratio <= target) return n;
    }
    return 0;  // rounding the roots left it above: the two-sided fix does
  };
  std::vector<std::int64_t> wanted(segments);
  for (;; ++r.acceleration_passes) {
    const bool jacobi = r.acceleration_passes < kJacobiSweeps;
    const bool backward = !jacobi && (r.acceleration_passes - kJacobiSweeps) % 2 == 1;
    wanted = duration;
    std::size_t worst_point = 0, worst_joint = 0;
    double worst = 1.0;
    for (std::size_t i = 0; i < p.numPoints() && segments > 0; ++i) {
      const std::size_t k = backward ? p.numPoints() - 1 - i : i;
      std::size_t j = 0;
      const double ratio =
          ratioAt(k, k == 0 ? 0 : duration[k - 1], k >= segments ? 0 : duration[k], &j);
      if (!(ratio > 1.0)) continue;
      if (ratio > worst) {
        worst = ratio;
        worst_point = k;
        worst_joint = j;
      }
      // Both sides by sqrt(r) (1 + slack): exactly r (1 + slack)^2 less, the only fix at an end.
      const double f = std::sqrt(ratio) * (1.0 + kAccelerationSlack);
      std::int64_t both[2] = {0, 0}, added_both = 0;
      for (std::size_t n = 0; n < 2; ++n) {
        const std::size_t s = k - 1 + n;  // k - 1 wraps for k = 0: skipped by s < segments
        if (s >= segments) continue;
        const double d = std::max(std::ceil(static_cast<double>(duration[s]) * f),
                                  static_cast<double>(duration[s]) + 1.0);
        both[n] = d <= kMaxProgramDuration_ns ? static_cast<std::int64_t>(d) : 0;
        if (both[n] == 0) {
          throw std::runtime_error("retiming for " + accelerationWhy(k, j) +
                                   " would make the program longer than " +
                                   shortestText(kMaxProgramDuration_s) + " s");
        }
        added_both += both[n] - duration[s];
      }
      std::size_t one_side = segments;  // none
      std::int64_t one = 0;
      if (k > 0 && k < segments) {
        const std::size_t side =
            std::abs(segmentVelocityOver(p.at(k + 1, j) - p.at(k, j), duration[k])) >
                    std::abs(segmentVelocityOver(p.at(k, j) - p.at(k - 1, j), duration[k - 1]))
                ? k
                : k - 1;
        one = oneSided(k, side);
        if (one > 0 && one - duration[side] < added_both) one_side = side;
      }
      auto request = [&](std::size_t s, std::int64_t d) {
        if (jacobi) {
          wanted[s] = std::max(wanted[s], d);
        } else {
          duration[s] = grow(duration[s], static_cast<double>(d), total, accelerationWhy(k, j));
        }
      };
      if (one_side < segments) {
        request(one_side, one);
      } else {
        for (std::size_t n = 0; n < 2; ++n) {
          if (both[n] > 0) request(k - 1 + n, both[n]);
        }
      }
    }
    if (worst == 1.0) break;
    if (r.acceleration_passes == kMaxAccelerationPasses) {
      throw std::runtime_error("retiming for " + accelerationWhy(worst_point, worst_joint) +
                               ": still above the limit (by " + shortestText(worst) + "x) after " +
                               std::to_string(kMaxAccelerationPasses) + " passes");
    }
    if (jacobi) {
      const std::string why = accelerationWhy(worst_point, worst_joint);
      for (std::size_t s = 0; s < segments; ++s) {
        if (wanted[s] > duration[s]) {
          duration[s] = grow(duration[s], static_cast<double>(wanted[s]), total, why);
        }
      }
    }
  }
  setDurations(p, duration);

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
