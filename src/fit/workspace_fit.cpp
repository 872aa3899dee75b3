#include "haptictwin/fit/workspace_fit.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <random>
#include <thread>

#include "haptictwin/adapter.hpp"
#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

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

// Runs work(worker, begin, end) on contiguous chunks of [0, n), one per worker, each on a thread
// of its own (the first on the caller's); the first exception is rethrown after all joined.
void splitAmong(std::size_t workers, std::size_t n,
                const std::function<void(std::size_t, std::size_t, std::size_t)>& work) {
  workers = std::max<std::size_t>(1, std::min(workers, n));
  std::vector<std::exception_ptr> failed(workers);
  std::vector<std::thread> threads;
  const auto run = [&](std::size_t w) {
    try {
      work(w, n * w / workers, n * (w + 1) / workers);
    } catch (...) {
      failed[w] = std::current_exception();
    }
  };
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(run, w);
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : failed) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace

IkWorkers::IkWorkers(const HapticRobotIk& ik, unsigned threads) : first_(ik) {
  if (threads > kMaxFitThreads) {
    throw ParameterError(std::to_string(threads) + " threads: at most " +
                         std::to_string(kMaxFitThreads));
  }
  const unsigned n = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
  for (unsigned k = 1; k < n; ++k) {
    copies_.push_back(std::make_unique<HapticRobotIk>(ik.getModelPtr(), ik.getSettings()));
  }
}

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
    q(i) = j.getSampleLower() + u(i) * (j.getSampleUpper() - j.getSampleLower());
  }
  return q;
}

double FitResult::coverage() const {
  return samples.empty() ? 0.0 : double(reachable()) / double(samples.size());
}

FitResult checkFit(const RobotModel& pr, const IkWorkers& ik, const FitPlacement& placement,
                   const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                   FitSeeding seeding) {
  checkCount(q_PR.size());
  FitResult r;
  r.samples.resize(q_PR.size());
  if (seeding == FitSeeding::kContinuous) {
    // Along a session the next row starts from this one's solution (also a refused one: it is
    // verified, and near where the arm is); a row without one from home.
    Eigen::VectorXd seed = q_HR_home;
    for (std::size_t k = 0; k < q_PR.size(); ++k) {
      r.samples[k] = checkOne(pr, ik.at(0), placement, q_PR[k], seed);
      seed = r.samples[k].ik.q.size() ? r.samples[k].ik.q : q_HR_home;
    }
  } else {
    splitAmong(ik.size(), q_PR.size(), [&](std::size_t w, std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        r.samples[k] = checkOne(pr, ik.at(w), placement, q_PR[k], q_HR_home);
      }
    });
  }
  for (const FitSample& s : r.samples) ++r.count[static_cast<int>(s.ik.reach)];
  return r;
}

FitResult checkFit(const RobotModel& pr, const HapticRobotIk& ik, const FitPlacement& placement,
                   const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                   FitSeeding seeding) {
  return checkFit(pr, IkWorkers(ik, 1), placement, q_PR, q_HR_home, seeding);
}

double coverageAtLeast(const RobotModel& pr, const IkWorkers& ik, const FitPlacement& placement,
                       const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                       double at_least) {
  if (q_PR.empty()) return 0.0;
  // The coverage if every sample not yet checked is reachable: an upper bound that only falls.
  // The stop compares this very value, so the one returned is below at_least whenever the
  // evaluation stopped (a threshold such as (1 - at_least) n can round across it by an ulp).
  const std::size_t total = q_PR.size();
  const auto upperBound = [total](std::size_t failed) {
    return static_cast<double>(total - failed) / static_cast<double>(total);
  };
  std::atomic<std::size_t> failed{0};
  std::atomic<bool> below{false};
  splitAmong(ik.size(), total, [&](std::size_t w, std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end && !below.load(std::memory_order_relaxed); ++k) {
      if (checkOne(pr, ik.at(w), placement, q_PR[k], q_HR_home).ik.reach == Reach::kReachable) {
        continue;
      }
      if (upperBound(failed.fetch_add(1) + 1) < at_least) below = true;
    }
  });
  // Below: an upper bound of the coverage, already below at_least; else every sample counted.
  return upperBound(failed.load());
}

std::vector<JointRegion> coverageByJointRange(const RobotModel& pr, const FitResult& result,
                                              int bins) {
  if (bins < 1) throw ParameterError("at least one slice per joint");
  std::vector<JointRegion> out;
  for (int i = 0; i < pr.getNumJoints(); ++i) {
    const Joint& j = pr.getJoint(i);
    const double lo = j.getSampleLower(), hi = j.getSampleUpper(), width = (hi - lo) / bins;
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
