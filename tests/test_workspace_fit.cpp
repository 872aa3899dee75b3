// The workspace fit check (docs/fit.md): the haptic robot's IK against our forward kinematics,
// the coverage of a PR that is the haptic robot itself, the coverage against scale, and the
// placement search on the excavator.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "haptictwin/adapter.hpp"
#include "haptictwin/fit/haptic_robot_ik.hpp"
#include "haptictwin/fit/placement_search.hpp"
#include "haptictwin/fit/workspace_fit.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"

namespace haptictwin {
namespace {

std::shared_ptr<const RobotModel> ur16e() {
  return std::make_shared<const RobotModel>(loadHapticRobotModel(HapticRobotSpec{}));
}

Eigen::VectorXd ur16eHome(const RobotModel& m) {
  return getHomeConfiguration(getBuiltinModel("ur16e"), m);
}

// |q - q_true| to first order in the residual: J dq = r, so |dq| <= |r| / sigma_min with r and
// J scaled alike (translation divided by the reach); 1e-12 rad for the rounding of q itself.
double jointErrorBound(const HapticRobotIk& ik, const IkSolution& s, const Eigen::VectorXd& q) {
  const Eigen::VectorXd sv = ik.scaledSingularValues(q);
  return (s.residual_m / ik.getReach_m() + s.residual_rad) / sv(sv.size() - 1) + 1e-12;
}

// Every pose of a configuration within max_condition_number is found, and every
// answer, for any pose, reproduces it to the tolerance by our own FK within the joint limits:
// the IK may miss a pose whose every solution is singular (measured: 1 in 10,000 random UR16e
// poses, condition number 3e5), never report a wrong solution.
TEST(HapticRobotIk, ReachablePosesAreSolvedToTheToleranceByOurOwnForwardKinematics) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  const std::vector<Eigen::VectorXd> u = sampleUnitCube(hr->getNumJoints(), 500, 7);
  std::size_t conditioned = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const Eigen::VectorXd q = unitToConfiguration(*hr, u[k]);
    const Eigen::Isometry3d X_HF = hr->calcX_RE(q);
    const IkSolution s = ik.solve(X_HF, ur16eHome(*hr));
    if (ik.conditionNumber(q) <= ik.getSettings().max_condition_number) {
      ++conditioned;
      ASSERT_EQ(s.reach, Reach::kReachable) << "sample " << k << ": " << toString(s.reach);
    }
    if (s.reach == Reach::kOutOfReach) {
      EXPECT_EQ(s.q.size(), 0) << "sample " << k;
      continue;
    }
    // Checked here again, independently of the solver's own acceptance.
    const Eigen::Isometry3d X = hr->calcX_RE(s.q);
    EXPECT_LE((X.translation() - X_HF.translation()).norm(), 1e-9) << "sample " << k;
    EXPECT_LE(Eigen::AngleAxisd(X.linear().transpose() * X_HF.linear()).angle(), 1e-9)
        << "sample " << k;
    for (int i = 0; i < hr->getNumJoints(); ++i) {
      EXPECT_GE(s.q(i), hr->getJoint(i).lower) << "sample " << k << " joint " << i;
      EXPECT_LE(s.q(i), hr->getJoint(i).upper) << "sample " << k << " joint " << i;
    }
  }
  EXPECT_GT(conditioned, u.size() / 2);
}

TEST(HapticRobotIk, UnreachablePosesAreReportedAsSuchWithoutASolution) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  const Eigen::VectorXd home = ur16eHome(*hr);
  // Beyond the reach bound, and just inside it where the arm, fully stretched, cannot turn the
  // flange to face back at the base.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 1.05 * ik.getReach_m(), 0.0, 0.0;
  Eigen::Isometry3d backwards = Eigen::Isometry3d::Identity();
  backwards.translation() << 0.0, 0.0, 0.98 * ik.getReach_m();
  backwards.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const Eigen::Isometry3d& X : {far, backwards}) {
    const IkSolution s = ik.solve(X, home);
    EXPECT_EQ(s.reach, Reach::kOutOfReach) << X.translation().transpose();
    EXPECT_EQ(s.q.size(), 0);
  }
  // A 4-joint SCARA cannot tilt its flange: a tilted pose within its reach has no solution.
  const auto scara = std::make_shared<const RobotModel>(loadHapticRobotModel({"scara", "", ""}));
  const HapticRobotIk scara_ik(scara, IkSettings{});
  // Elbow bent (stretched at q = 0 it is singular), mid-stroke.
  const Eigen::VectorXd q0 = unitToConfiguration(*scara, Eigen::Vector4d(0.3, 0.7, 0.5, 0.6));
  Eigen::Isometry3d tilted = scara->calcX_RE(q0);
  tilted.linear() = tilted.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  EXPECT_EQ(scara_ik.solve(tilted, q0).reach, Reach::kOutOfReach);
  // ... while its own poses are found, and judged within the motions it has (its condition
  // number over its 4 singular values).
  const IkSolution own = scara_ik.solve(scara->calcX_RE(q0), q0);
  EXPECT_EQ(own.reach, Reach::kReachable)
      << toString(own.reach) << ", condition number " << own.condition_number;
}

// Every configuration the haptic robot itself can hold away from its singularities is covered:
// a sample is refused only where its own configuration is closer to one than allowed (the IK
// may have found a better-conditioned solution of the same pose, never a worse one).
TEST(WorkspaceFit, TheHapticRobotItselfAtScaleOneIsCoveredWhole) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  std::vector<Eigen::VectorXd> q;
  for (const Eigen::VectorXd& u : sampleUnitCube(6, 300, 3))
    q.push_back(unitToConfiguration(*hr, u));
  const FitResult r = checkFit(*hr, ik, FitPlacement{}, q, ur16eHome(*hr), FitSeeding::kHome);
  std::size_t conditioned = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const bool own_ok = ik.conditionNumber(q[k]) <= ik.getSettings().max_condition_number;
    conditioned += own_ok;
    if (own_ok) {
      EXPECT_EQ(r.samples[k].ik.reach, Reach::kReachable) << "sample " << k;
    }
    EXPECT_NE(r.samples[k].ik.reach, Reach::kJointLimits) << "sample " << k;
  }
  std::cout << "[ measured ] " << r.reachable() << " of " << q.size() << " reachable, "
            << conditioned << " conditioned in their own configuration\n";
  EXPECT_GE(r.reachable(), conditioned);
  EXPECT_EQ(r.count[static_cast<int>(Reach::kJointLimits)], 0u);
}

TEST(WorkspaceFit, AlongASessionTheIkReproducesTheJointValues) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  const Eigen::VectorXd home = ur16eHome(*hr);
  std::vector<Eigen::VectorXd> q;
  for (int k = 0; k <= 400; ++k) {  // 4 s at 100 Hz, every joint on its own sine
    Eigen::VectorXd row = home;
    for (int i = 0; i < 6; ++i) row(i) += 0.4 * std::sin(0.01 * k * (1.0 + 0.3 * i));
    q.push_back(row);
  }
  const FitResult r = checkFit(*hr, ik, FitPlacement{}, q, home, FitSeeding::kContinuous);
  ASSERT_EQ(r.reachable(), q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const IkSolution& s = r.samples[k].ik;
    EXPECT_LE((s.q - q[k]).norm(), jointErrorBound(ik, s, q[k])) << "row " << k;
  }
}

TEST(WorkspaceFit, CoverageFallsWithScale) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  const std::vector<Eigen::VectorXd> u = sampleUnitCube(6, 300, 11);
  double previous = 2.0;
  for (double scale : {1.0, 1.25, 1.5, 2.0, 3.0}) {
    const RobotModel pr = loadBuiltinModel("ur16e", scale);
    std::vector<Eigen::VectorXd> q;
    for (const Eigen::VectorXd& x : u) q.push_back(unitToConfiguration(pr, x));
    const double c =
        checkFit(pr, ik, FitPlacement{}, q, ur16eHome(*hr), FitSeeding::kHome).coverage();
    std::cout << "[ measured ] scale " << scale << ": coverage " << c << "\n";
    EXPECT_LE(c, previous) << "scale " << scale;
    previous = c;
  }
  EXPECT_LT(previous, 0.2);
}

// Split among workers, the check gives what one thread gives, sample by sample; the pruned
// coverage is below its threshold exactly when the whole coverage is.
TEST(WorkspaceFit, WorkersGiveTheOneThreadsAnswer) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  const RobotModel pr = loadBuiltinModel("excavator");
  std::vector<Eigen::VectorXd> q;
  for (const Eigen::VectorXd& u : sampleUnitCube(4, 120, 9))
    q.push_back(unitToConfiguration(pr, u));
  const FitResult one = checkFit(pr, ik, FitPlacement{}, q, ur16eHome(*hr), FitSeeding::kHome);
  const IkWorkers three(ik, 3);
  ASSERT_EQ(three.size(), 3u);
  const FitResult split = checkFit(pr, three, FitPlacement{}, q, ur16eHome(*hr), FitSeeding::kHome);
  ASSERT_EQ(split.samples.size(), one.samples.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    EXPECT_EQ(split.samples[k].ik.reach, one.samples[k].ik.reach) << "sample " << k;
    EXPECT_EQ(split.samples[k].ik.q, one.samples[k].ik.q) << "sample " << k;
  }
  const double c = one.coverage();
  ASSERT_GT(c, 0.0);
  ASSERT_LT(c, 1.0);
  for (double at_least : {0.0, c - 0.05, c, std::nextafter(c, 2.0), c + 0.05}) {
    for (const IkWorkers* w : {&three}) {
      const double got = coverageAtLeast(pr, *w, FitPlacement{}, q, ur16eHome(*hr), at_least);
      if (c >= at_least) {
        EXPECT_EQ(got, c) << "at least " << at_least;
      } else {
        EXPECT_LT(got, at_least) << "at least " << at_least;
      }
    }
  }
}

// The 1:10 excavator (1.7 m across) does not fit the UR16e (1.1 m reach) at identity: the
// search over placement and scale finds where it does, and each coverage it reports is the
// check's own at that placement.
TEST(PlacementSearch, FindsWhereTheExcavatorFits) {
  const auto hr = ur16e();
  const HapticRobotIk ik(hr, IkSettings{});
  const double recommended = getBuiltinModel("excavator").chain.scale;
  const std::vector<Eigen::VectorXd> u = sampleUnitCube(4, 100, 5);
  const ModelAtScale at = [](double s) {
    return std::make_shared<const RobotModel>(loadBuiltinModel("excavator", s));
  };
  const auto coverageAt = [&](double scale, const Eigen::Isometry3d& X_HR) {
    const auto pr = at(scale);
    std::vector<Eigen::VectorXd> q;
    for (const Eigen::VectorXd& x : u) q.push_back(unitToConfiguration(*pr, x));
    FitPlacement p;
    p.X_HR = X_HR;
    return checkFit(*pr, ik, p, q, ur16eHome(*hr), FitSeeding::kHome).coverage();
  };
  SearchBounds b;
  b.x_m[0] = b.y_m[0] = -0.6;
  b.x_m[1] = b.y_m[1] = 0.6;
  b.z_m[0] = -0.3;
  b.z_m[1] = 0.3;
  b.yaw_rad[0] = -M_PI;
  b.yaw_rad[1] = M_PI;
  b.resolution_m = 0.05;
  b.resolution_rad = 0.2;
  b.scales = {recommended, 0.75 * recommended, 0.5 * recommended};
  const double before = coverageAt(recommended, Eigen::Isometry3d::Identity());
  const std::vector<PlacementCandidate> found =
      searchPlacement(at, IkWorkers(ik, 2), Eigen::Isometry3d::Identity(),
                      Eigen::Isometry3d::Identity(), u, ur16eHome(*hr), b);
  ASSERT_EQ(found.size(), b.scales.size());
  double best = 0.0;
  for (const PlacementCandidate& c : found) {
    std::cout << "[ measured ] excavator at scale " << c.scale << ": coverage " << c.coverage
              << " at x " << c.placement.x << " y " << c.placement.y << " z " << c.placement.z
              << " yaw " << c.placement.yaw << " (" << c.evaluations << " evaluations)\n";
    EXPECT_DOUBLE_EQ(coverageAt(c.scale, c.X_HR), c.coverage) << "scale " << c.scale;
    best = std::max(best, c.coverage);
  }
  std::cout << "[ measured ] at identity and scale " << recommended << ": " << before << "\n";
  EXPECT_LT(before, 0.9);
  EXPECT_GE(best, 0.95);
  // At the recommended scale the search does not do worse than where it started.
  EXPECT_GE(found[0].coverage, before);
}

}  // namespace
}  // namespace haptictwin
