// Does the programmed robot, placed at X_HR with the handle at X_EF, fit the haptic robot? Each
// configuration of the PR (sampled from its joint space, or a recorded session's rows) gives its
// E pose X_RE, the flange pose the haptic robot must reach, X_HF* = X_HR X_RE X_EF (eq. 23), and
// the haptic robot's IK says whether it can (docs/fit.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haptictwin/fit/haptic_robot_ik.hpp"
#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

/// Most configurations one check takes (a sample count or a session's rows): each result is
/// held (about 1.2 kB with its CSV row, measured: 120 MB for 100,000), so at most 1.2 GB; at up
/// to 11 ms of IK for an unreachable pose, a check stays under three hours.
inline constexpr std::size_t kMaxFitSamples = 1'000'000;

/// `count` points of the unit cube [0, 1)^n, uniform, from `seed` (the same for the same
/// arguments): the PR's configurations at any scale (unitToConfiguration).
std::vector<Eigen::VectorXd> sampleUnitCube(int n, std::size_t count, std::uint64_t seed);

/// The configuration of `model` at the unit point u: each joint's limits (one turn, [-pi, pi),
/// for a continuous joint) mapped linearly. Rad or m.
Eigen::VectorXd unitToConfiguration(const RobotModel& model, const Eigen::VectorXd& u);

/// Where the twin is placed in the haptic robot.
struct FitPlacement {
  Eigen::Isometry3d X_HR = Eigen::Isometry3d::Identity();  ///< R in H (m)
  Eigen::Isometry3d X_EF = Eigen::Isometry3d::Identity();  ///< F in E (m)
};

/// One configuration's answer.
struct FitSample {
  Eigen::VectorXd q_PR;  ///< rad or m
  Eigen::Isometry3d X_RE = Eigen::Isometry3d::Identity(), X_HF = Eigen::Isometry3d::Identity();
  IkSolution ik;
};

struct FitResult {
  std::vector<FitSample> samples;
  std::size_t count[4] = {0, 0, 0, 0};  ///< by Reach
  std::size_t reachable() const { return count[static_cast<int>(Reach::kReachable)]; }
  /// Fraction reachable, in [0, 1] (0 for no samples).
  double coverage() const;
};

/// The IK of several worker threads: the given one and copies of it (the same model, settings
/// and fixed starts, so a pose gets the same answer from each). Threads 0: one per core.
class IkWorkers {
 public:
  IkWorkers(const HapticRobotIk& ik, unsigned threads);
  std::size_t size() const { return 1 + copies_.size(); }
  const HapticRobotIk& at(std::size_t i) const { return i == 0 ? first_ : *copies_[i - 1]; }

 private:
  const HapticRobotIk& first_;
  std::vector<std::unique_ptr<HapticRobotIk>> copies_;
};

/// Most worker threads (`--threads`).
inline constexpr unsigned kMaxFitThreads = 256;

/// How the IK is started for each configuration.
enum class FitSeeding {
  kHome,       ///< from q_HR_home every time: independent samples (a sampled workspace)
  kContinuous  ///< from the previous solution (the first from q_HR_home): a session's rows
};

/// Checks every configuration. q_PR: rad or m, the PR's joints in chain order. With kHome the
/// configurations are split among the workers (the result is the same for any number of them);
/// kContinuous runs in order on the first.
FitResult checkFit(const RobotModel& pr, const IkWorkers& ik, const FitPlacement& placement,
                   const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                   FitSeeding seeding);
/// The same on one thread.
FitResult checkFit(const RobotModel& pr, const HapticRobotIk& ik, const FitPlacement& placement,
                   const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                   FitSeeding seeding);

/// The coverage only, split among the workers, stopping as soon as it cannot reach `at_least`:
/// the value returned is then below at_least (not the exact coverage), else exact. Whether it
/// is below at_least does not depend on the number of workers. For the placement search.
double coverageAtLeast(const RobotModel& pr, const IkWorkers& ik, const FitPlacement& placement,
                       const std::vector<Eigen::VectorXd>& q_PR, const Eigen::VectorXd& q_HR_home,
                       double at_least);

/// Coverage over one slice of one PR joint's range: where the fit fails.
struct JointRegion {
  int joint = 0;
  double lower = 0.0, upper = 0.0;  ///< rad or m: the slice [lower, upper)
  std::size_t samples = 0, reachable = 0;
  double coverage() const { return samples == 0 ? 0.0 : double(reachable) / double(samples); }
};

/// Each PR joint's range cut into `bins` equal slices (one turn for a continuous joint), with the
/// result's coverage in each.
std::vector<JointRegion> coverageByJointRange(const RobotModel& pr, const FitResult& result,
                                              int bins);

}  // namespace haptictwin
