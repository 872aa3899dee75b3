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

// The relative target a fixed point's acceleration aims at: 1 / (1 + slack)^2 of its limit.
constexpr double kAccelerationTarget =
    1.0 / ((1.0 + kAccelerationSlack) * (1.0 + kAccelerationSlack));

// A point above its acceleration limit: where, at which joint, by how much (|a| / amax).
struct PointExcess {
  std::size_t point = 0, joint = 0;
  double ratio = 1.0;  // 1: none above
};

// The two-sided fix of a point: the new durations (ns) of the segments before and after it (0
// where there is none, at an end), and the time they add together.
struct TwoSidedFix {
  std::int64_t duration[2] = {0, 0};
  std::int64_t added = 0;
};

// The work of retimeProgram on one program: its segment durations (ns), their sum, and the
// passes that lengthen them. `p` is the program being retimed: its positions are read, its times
// are written from the durations only by setDurations.
class Retiming {
 public:
  Retiming(JointProgram& p, const std::vector<ProgramJointLimit>& limits)
      : p_(p), limits_(limits), segments_(p.numSegments()), duration_(segments_) {
    for (std::size_t k = 0; k < segments_; ++k) duration_[k] = p_.time_ns[k + 1] - p_.time_ns[k];
    total_ = p_.time_ns.empty() ? 0 : p_.time_ns.back() - p_.time_ns.front();
  }

  const std::vector<std::int64_t>& durations() const { return duration_; }

  // Velocity: each segment slowed to the duration its worst joint needs, then 1 ns nudges where
  // the check's own arithmetic still finds it above; leaves p_'s times at the new durations.
  // Returns how many segments were slowed.
  std::size_t velocityPass() {
    std::vector<bool> slowed(segments_, false);
    slowToVelocityLimits(slowed);
    nudgeVelocityRounding(slowed);
    return static_cast<std::size_t>(std::count(slowed.begin(), slowed.end(), true));
  }

  // Acceleration (docs/program.md, "Retiming"): sweeps over the points until none is above its
  // limit. The first kJacobiSweeps sweeps compute every point from the same times (a segment that
  // two points slow takes the larger duration); then sweeps alternate forward and backward, each
  // fix applied at once, so that a slowing propagates along the program within one sweep.
  // Returns the number of sweeps that found a point above (the last one finds none); throws
  // after kMaxAccelerationPasses.
  std::size_t accelerationPass() {
    std::vector<std::int64_t> wanted(segments_);
    for (std::size_t pass = 0;; ++pass) {
      const bool jacobi = pass < kJacobiSweeps;
      const bool backward = !jacobi && (pass - kJacobiSweeps) % 2 == 1;
      wanted = duration_;
      const PointExcess worst = sweep(backward, jacobi ? &wanted : nullptr);
      if (worst.ratio == 1.0) return pass;
      if (pass == kMaxAccelerationPasses) {
        throw std::runtime_error("retiming for " + accelerationWhy(worst.point, worst.joint) +
                                 ": still above the limit (by " + shortestText(worst.ratio) +
                                 "x) after " + std::to_string(kMaxAccelerationPasses) + " passes");
      }
      if (jacobi) applyWanted(wanted, accelerationWhy(worst.point, worst.joint));
    }
  }

 private:
  std::string limitText(std::size_t j, const char* what, double value, const char* unit) const {
    return "joint " + p_.joint_names[j] + " (" + what + " limit " + shortestText(value) + " " +
           unit + ")";
  }

  std::string accelerationWhy(std::size_t k, std::size_t j) const {
    return limitText(j, "acceleration", limits_[j].max_acceleration, "rad/s^2 or m/s^2") + " at " +
           where(p_, k);
  }

  // The velocity estimate: each segment on which a joint is above its limit made
  // ceil(|dq| / vmax) ns for its worst joint (one that rounding alone puts above is left to the
  // nudges).
  void slowToVelocityLimits(std::vector<bool>& slowed) {
    for (std::size_t k = 0; k < segments_; ++k) {
      for (std::size_t j = 0; j < p_.numJoints(); ++j) {
        const double vmax = limits_[j].max_velocity;
        if (!(std::abs(p_.segmentVelocity(k, j)) > vmax)) continue;
        const double wanted = std::abs(p_.at(k + 1, j) - p_.at(k, j)) / vmax * 1e9;
        if (wanted <= static_cast<double>(duration_[k])) continue;  // rounding: nudged below
        duration_[k] = grow(duration_[k], wanted, total_,
                            limitText(j, "velocity", vmax, "rad/s or m/s") +
                                " on the segment from " + where(p_, k));
        slowed[k] = true;
      }
    }
  }

  // The check's own arithmetic decides: a segment still 1 ulp above gets 1 ns more, until none
  // is (at most kMaxVelocityNudges times, else a logic error).
  void nudgeVelocityRounding(std::vector<bool>& slowed) {
    for (int nudge = 0;; ++nudge) {
      setDurations(p_, duration_);
      bool any = false;
      for (std::size_t k = 0; k < segments_; ++k) {
        for (std::size_t j = 0; j < p_.numJoints(); ++j) {
          if (std::abs(p_.segmentVelocity(k, j)) > limits_[j].max_velocity) {
            duration_[k] = grow(duration_[k], 0.0, total_,
                                limitText(j, "velocity", limits_[j].max_velocity, "rad/s or m/s"));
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
  }

  // The worst |a| / amax at point k with these adjacent durations (ns; 0: none, at an end), and
  // its joint in *joint (left as it is when no joint has an acceleration limit or all are at 0).
  double ratioAt(std::size_t k, std::int64_t before, std::int64_t after, std::size_t* joint) const {
    double worst = 0.0;
    for (std::size_t j = 0; j < p_.numJoints(); ++j) {
      const double amax = limits_[j].max_acceleration;
      if (!(amax > 0.0)) continue;
      const double v_before =
          k == 0 ? 0.0 : segmentVelocityOver(p_.at(k, j) - p_.at(k - 1, j), before);
      const double v_after =
          k >= segments_ ? 0.0 : segmentVelocityOver(p_.at(k + 1, j) - p_.at(k, j), after);
      const double ratio = std::abs(pointAccelerationOver(v_before, v_after, before, after)) / amax;
      if (ratio > worst) {
        worst = ratio;
        *joint = j;
      }
    }
    return worst;
  }

  // One sweep of the acceleration pass, forward or backward: every point above its limit gets
  // its fix, requested in *wanted (a Jacobi sweep: every point sees the same durations) or, when
  // wanted is null, applied at once. Returns the worst point above (ratio 1: none).
  PointExcess sweep(bool backward, std::vector<std::int64_t>* wanted) {
    PointExcess worst;
    for (std::size_t i = 0; i < p_.numPoints() && segments_ > 0; ++i) {
      const std::size_t k = backward ? p_.numPoints() - 1 - i : i;
      std::size_t j = 0;
      const double ratio =
          ratioAt(k, k == 0 ? 0 : duration_[k - 1], k >= segments_ ? 0 : duration_[k], &j);
      if (!(ratio > 1.0)) continue;
      if (ratio > worst.ratio) {
        worst.ratio = ratio;
        worst.point = k;
        worst.joint = j;
      }
      fixPoint(k, j, ratio, wanted);
    }
    return worst;
  }

  // Point k, above its limit by `ratio` (worst at joint j), fixed by the cheaper (less time
  // added) of the two fixes: the one-sided one when there is one and it adds strictly less,
  // else the two-sided one (the only fix at an end). Requested in *wanted (the larger duration
  // wins), or applied at once when wanted is null.
  void fixPoint(std::size_t k, std::size_t j, double ratio, std::vector<std::int64_t>* wanted) {
    const TwoSidedFix both = twoSidedFix(k, j, ratio);
    std::size_t one_side = segments_;  // none
    std::int64_t one = 0;
    if (k > 0 && k < segments_) {
      const std::size_t side = fasterSide(k, j);
      one = oneSidedFix(k, side);
      if (one > 0 && one - duration_[side] < both.added) one_side = side;
    }
    auto request = [&](std::size_t s, std::int64_t d) {
      if (wanted != nullptr) {
        (*wanted)[s] = std::max((*wanted)[s], d);
      } else {
        duration_[s] = grow(duration_[s], static_cast<double>(d), total_, accelerationWhy(k, j));
      }
    };
    if (one_side < segments_) {
      request(one_side, one);
    } else {
      for (std::size_t n = 0; n < 2; ++n) {
        if (both.duration[n] > 0) request(k - 1 + n, both.duration[n]);
      }
    }
  }

  // Both sides by sqrt(r) (1 + slack): the point's acceleration exactly r (1 + slack)^2 less.
  // Throws when a side would exceed the program's bound.
  TwoSidedFix twoSidedFix(std::size_t k, std::size_t j, double ratio) const {
    const double f = std::sqrt(ratio) * (1.0 + kAccelerationSlack);
    TwoSidedFix fix;
    for (std::size_t n = 0; n < 2; ++n) {
      const std::size_t s = k - 1 + n;  // k - 1 wraps for k = 0: skipped by s < segments
      if (s >= segments_) continue;
      const double d = std::max(std::ceil(static_cast<double>(duration_[s]) * f),
                                static_cast<double>(duration_[s]) + 1.0);
      fix.duration[n] = d <= kMaxProgramDuration_ns ? static_cast<std::int64_t>(d) : 0;
      if (fix.duration[n] == 0) {
        throw std::runtime_error("retiming for " + accelerationWhy(k, j) +
                                 " would make the program longer than " +
                                 shortestText(kMaxProgramDuration_s) + " s");
      }
      fix.added += fix.duration[n] - duration_[s];
    }
    return fix;
  }

  // The segment of interior point k on which joint j is faster (the one-sided fix's side: a
  // ramp is fixed on its fast side, which slowing the slow side would make steeper).
  std::size_t fasterSide(std::size_t k, std::size_t j) const {
    return std::abs(segmentVelocityOver(p_.at(k + 1, j) - p_.at(k, j), duration_[k])) >
                   std::abs(segmentVelocityOver(p_.at(k, j) - p_.at(k - 1, j), duration_[k - 1]))
               ? k
               : k - 1;
  }

  // The smallest duration (ns) of segment `side` of point k, the other kept, at which the point
  // is at or below target; 0 when there is none within the program's bound. With D the side's
  // duration (s), dq its step, v and T the other side's velocity and duration, each joint needs
  // |dq - v D| <= a (D^2 + T D) / 2: two quadratics in D, each failing only strictly between its
  // real roots. The smallest D above the current one outside every such interval, rounded up
  // to whole ns and confirmed with the check's own arithmetic.
  std::int64_t oneSidedFix(std::size_t k, std::size_t side) const {
    const std::size_t other = side == k ? k - 1 : k;
    const double T = static_cast<double>(duration_[other]) * 1e-9;
    std::vector<std::pair<double, double>> gaps;  // s: open intervals where some joint fails
    for (std::size_t j = 0; j < p_.numJoints(); ++j) {
      const double a = limits_[j].max_acceleration * kAccelerationTarget;
      if (!(a > 0.0)) continue;
      const double dq = p_.at(side + 1, j) - p_.at(side, j);
      const double v = segmentVelocityOver(p_.at(other + 1, j) - p_.at(other, j), duration_[other]);
      for (const double sign : {1.0, -1.0}) {  // a/2 D^2 + (a T/2 + sign v) D - sign dq >= 0
        const double c2 = 0.5 * a, c1 = 0.5 * a * T + sign * v, c0 = -sign * dq;
        const double disc = c1 * c1 - 4.0 * c2 * c0;
        if (!(disc > 0.0)) continue;
        const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
        const double r1 = q / c2, r2 = q != 0.0 ? c0 / q : r1;
        gaps.emplace_back(std::min(r1, r2), std::max(r1, r2));
      }
    }
    double d = static_cast<double>(duration_[side] + 1) * 1e-9;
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
    if (!(ns <= kMaxProgramDuration_ns - static_cast<double>(total_ - duration_[side]))) return 0;
    std::size_t j = 0;
    for (auto n = static_cast<std::int64_t>(ns), last = n + kMaxRootNudges; n <= last; ++n) {
      const double ratio =
          side == k ? ratioAt(k, duration_[k - 1], n, &j) : ratioAt(k, n, duration_[k], &j);
      if (ratio <= kAccelerationTarget) return n;
    }
    return 0;  // rounding the roots left it above: the two-sided fix does
  }

  // After a Jacobi sweep: each segment to the largest duration a point asked of it.
  void applyWanted(const std::vector<std::int64_t>& wanted, const std::string& why) {
    for (std::size_t s = 0; s < segments_; ++s) {
      if (wanted[s] > duration_[s]) {
        duration_[s] = grow(duration_[s], static_cast<double>(wanted[s]), total_, why);
      }
    }
  }

  JointProgram& p_;
  const std::vector<ProgramJointLimit>& limits_;
  const std::size_t segments_;
  std::vector<std::int64_t> duration_;  // ns, segment k from point k to k + 1
  std::int64_t total_ = 0;              // ns, the program's duration (their sum)
};

}  // namespace

RetimedProgram retimeProgram(const JointProgram& program,
                             const std::vector<ProgramJointLimit>& limits) {
  checkProgramLimits(program, limits);  // refuses limits that do not fit the program
  RetimedProgram r;
  r.program = program;
  Retiming retiming(r.program, limits);
  r.velocity_segments = retiming.velocityPass();
  r.acceleration_passes = retiming.accelerationPass();
  const std::vector<std::int64_t>& duration = retiming.durations();
  setDurations(r.program, duration);

  r.segment_factor.resize(duration.size());
  for (std::size_t k = 0; k < duration.size(); ++k) {
    r.segment_factor[k] = static_cast<double>(duration[k]) /
                          static_cast<double>(program.time_ns[k + 1] - program.time_ns[k]);
  }
  r.duration_before_s = program.duration_s();
  r.duration_after_s = r.program.duration_s();
  if (!withinLimits(checkProgramLimits(r.program, limits))) {
    throw std::logic_error("retimeProgram: the retimed program is above a limit");
  }
  return r;
}

}  // namespace haptictwin
