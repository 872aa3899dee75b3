#include "haptictwin/fit/workspace_fit.hpp"

#include <cmath>
#include <random>

#include "haptictwin/adapter.hpp"
#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

double sampleLower(const Joint& j) {
  return j.hasPositionLimits() ? j.lower : -M_PI;
}
double sampleUpper(const Joint& j) {
  return j.hasPositionLimits() ? j.upper : M_PI;
}

void checkCount(std::size_t count) {
  if (count > kMaxFitSamples) {
    throw ParameterError(std::to_string(count) + " configurations to check: at most " +
                         std::to_string(kMaxFitSamples));
  }
}

FitSample checkOne(const RobotModel& pr, const HapticRobotIk& ik, const FitPlacement& placement,
                   const Eigen::VectorXd& q_PR, const Eigen::VectorXd& seed) {
  FitSample s;
  s.q_PR = q_PR;
  s.X_RE = pr.calcX_RE(q_PR);
  s.X_HF = calcX_HF_setpoint(placement.X_HR, s.X_RE, placement.X_EF);
  s.ik = ik.solve(s.X_HF, seed);
  return s;
}

}  // namespace

std::vector<Eigen::VectorXd> sampleUnitCube(int n, std::size_t count, std::uint64_t seed) {
  checkCount(count);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::VectorXd> out(count, Eigen::VectorXd(n));
  for (Eigen::VectorXd& u : out) {
    for (int i = 0; i < n; ++i) u(i) = unit(rng);
  }
  return out;
}

Eigen::VectorXd unitToConfiguration(const RobotModel& model, const Eigen::VectorXd& u) {
  Eigen::VectorXd q(model.getNumJoints());
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    q(i) = sampleLower(j) + u(i) * (sampleUpper(j) - sampleLower(j));
  }
  return q;
}

double FitResult::coverage() const {
  return samples.empty() ? 0.0 : double(reachable()) / double(samples.size());
}

FitResult checkFit(const RobotModel& pr, const HapticRobotIk& ik, const FitPlacement& placement,
                   const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                   FitSeeding seeding) {
  checkCount(q_PR.size());
  FitResult r;
  r.samples.reserve(q_PR.size());
  Eigen::VectorXd seed = q_HR_home;
  for (const Eigen::VectorXd& q : q_PR) {
    r.samples.push_back(checkOne(pr, ik, placement, q, seed));
    const IkSolution& s = r.samples.back().ik;
    ++r.count[static_cast<int>(s.reach)];
    // Along a session the next row starts from this one's solution (also a refused one: it is
    // verified, and near where the arm is); a row without one from home.
    if (seeding == FitSeeding::kContinuous) seed = s.q.size() ? s.q : q_HR_home;
  }
  return r;
}

double coverageAtLeast(const RobotModel& pr, const HapticRobotIk& ik, const FitPlacement& placement,
                       const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                       double at_least) {
  const double n = static_cast<double>(q_PR.size());
  if (q_PR.empty()) return 0.0;
  std::size_t reachable = 0, failed = 0;
  for (const Eigen::VectorXd& q : q_PR) {
    if (checkOne(pr, ik, placement, q, q_HR_home).ik.reach == Reach::kReachable) {
      ++reachable;
    } else if (double(++failed) > (1.0 - at_least) * n) {
      return double(q_PR.size() - failed) / n;  // an upper bound, already below at_least
    }
  }
  return double(reachable) / n;
}

std::vector<JointRegion> coverageByJointRange(const RobotModel& pr, const FitResult& result,
                                              int bins) {
  if (bins < 1) throw ParameterError("at least one slice per joint");
  std::vector<JointRegion> out;
  for (int i = 0; i < pr.getNumJoints(); ++i) {
    const Joint& j = pr.getJoint(i);
    const double lo = sampleLower(j), hi = sampleUpper(j), width = (hi - lo) / bins;
    const std::size_t first = out.size();
    for (int b = 0; b < bins; ++b) {
      JointRegion g;
      g.joint = i;
      g.lower = lo + b * width;
      g.upper = b + 1 == bins ? hi : lo + (b + 1) * width;
      out.push_back(g);
    }
    for (const FitSample& s : result.samples) {
      const double q = s.q_PR(i);
      int b = width > 0.0 ? static_cast<int>(std::floor((q - lo) / width)) : 0;
      b = std::max(0, std::min(bins - 1, b));
      JointRegion& g = out[first + static_cast<std::size_t>(b)];
      ++g.samples;
      if (s.ik.reach == Reach::kReachable) ++g.reachable;
    }
  }
  return out;
}

}  // namespace haptictwin
