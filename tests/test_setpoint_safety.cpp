// Safety on the flange setpoint: the per-cycle step/speed limiter and the start-up ramp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/node/setpoint_limiter.hpp"
#include "haptictwin/node/startup_ramp.hpp"
#include "haptictwin/sim/rotation_math.hpp"

namespace haptictwin {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Isometry3d makePose(const Eigen::Vector3d& p, const Eigen::Vector3d& rotation_vector) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  X.linear() = calcRotationMatrix(rotation_vector);
  return X;
}

Eigen::Vector3d relativeRotationVector(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b) {
  return calcRotationVector(X_a.linear().transpose() * X_b.linear());
}

// --- SetpointLimiter ---

struct LimiterCase {
  double dt_s;
  double expected_step_m;    // min(max_step_m, max_speed_mps * dt)
  double expected_step_rad;  // min(max_step_rad, max_speed_radps * dt)
};

TEST(SetpointLimiter, StepIsBoundedByBothBoundsAndKeepsTheDirection) {
  const SetpointLimits limits;  // 5 mm, 0.02 rad per cycle; 1 m/s, 3 rad/s
  const Eigen::Isometry3d start = makePose({0.4, -0.1, 0.3}, {0.1, 0.2, -0.3});
  const Eigen::Isometry3d goal = makePose({0.6, 0.2, 0.1}, {-0.5, 0.9, 0.4});
  // 1 ms: the speed bounds act (1 mm, 3 mrad); 20 ms: the step bounds act (5 mm, 0.02 rad).
  for (const LimiterCase& c : {LimiterCase{1e-3, 1e-3, 3e-3}, LimiterCase{0.02, 5e-3, 0.02}}) {
    SetpointLimiter limiter(limits, start);
    const Eigen::Vector3d dir_p = (goal.translation() - start.translation()).normalized();
    const Eigen::Vector3d axis =
        relativeRotationVector(start, goal).normalized();  // in the start orientation's frame
    Eigen::Isometry3d prev = start;
    for (int i = 0; i < 20; ++i) {
      const Eigen::Isometry3d& out = limiter.limit(c.dt_s, goal);
      const Eigen::Vector3d dp = out.translation() - prev.translation();
      EXPECT_NEAR(dp.norm(), c.expected_step_m, 1e-12) << "dt " << c.dt_s << " cycle " << i;
      EXPECT_TRUE(dp.normalized().isApprox(dir_p, 1e-9));  // along the straight line
      const Eigen::Vector3d dr = relativeRotationVector(prev, out);
      EXPECT_NEAR(dr.norm(), c.expected_step_rad, 1e-9) << "dt " << c.dt_s << " cycle " << i;
      // Far from the goal, every step turns about the same axis (the first relative rotation's),
      // expressed in the current orientation's frame: R_prev^T R_goal keeps that axis.
      EXPECT_TRUE(dr.normalized().isApprox(axis, 1e-9)) << dr.transpose();
      EXPECT_TRUE(relativeRotationVector(out, goal).normalized().isApprox(axis, 1e-9));
      // Output stays a rotation.
      EXPECT_TRUE((out.linear().transpose() * out.linear()).isIdentity(1e-12));
      prev = out;
    }
    const bool speed_acts = c.dt_s < 5e-3;
    EXPECT_EQ(limiter.getNumSpeedLimited(), speed_acts ? 20u : 0u);
    EXPECT_EQ(limiter.getNumStepLimited(), speed_acts ? 0u : 20u);
    EXPECT_EQ(limiter.getNumRejected(), 0u);
  }
}

TEST(SetpointLimiter, TranslationAndRotationCountedSeparatelyInOneCycle) {
  // dt = 6 ms: translation speed bound 6 mm > 5 mm step (step acts); rotation speed bound
  // 0.018 rad < 0.02 rad step (speed acts). The cycle counts in both.
  SetpointLimiter limiter(SetpointLimits{}, Eigen::Isometry3d::Identity());
  limiter.limit(6e-3, makePose({1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}));
  EXPECT_NEAR(limiter.getOutput().translation().norm(), 5e-3, 1e-12);
  EXPECT_NEAR(calcRotationVector(limiter.getOutput().linear()).z(), 0.018, 1e-12);
  EXPECT_EQ(limiter.getNumStepLimited(), 1u);
  EXPECT_EQ(limiter.getNumSpeedLimited(), 1u);
  // Only the rotation far off: only the rotation's bound counts.
  limiter.reset(Eigen::Isometry3d::Identity());
  EXPECT_EQ(limiter.getNumStepLimited(), 0u);
  limiter.limit(6e-3, makePose({0.001, 0.0, 0.0}, {0.0, 0.0, 1.0}));
  EXPECT_EQ(limiter.getOutput().translation().x(), 0.001);
  EXPECT_EQ(limiter.getNumStepLimited(), 0u);
  EXPECT_EQ(limiter.getNumSpeedLimited(), 1u);
}

TEST(SetpointLimiter, ReachesTheTargetExactlyAndStopsCounting) {
  const Eigen::Isometry3d goal = makePose({0.05, -0.02, 0.01}, {0.03, -0.02, 0.01});
  SetpointLimiter limiter(SetpointLimits{}, Eigen::Isometry3d::Identity());
  int cycles = 0;
  while (!limiter.getOutput().isApprox(goal, 0.0) && cycles < 10000) {
    limiter.limit(2e-3, goal);
    ++cycles;
  }
  // 2 ms: 2 mm and 6 mrad per cycle; the translation (54.8 mm) takes the longest, 28 cycles
  // (the rotation, 37 mrad, 7).
  EXPECT_EQ(cycles, 28);
  EXPECT_EQ(limiter.getOutput().matrix(), goal.matrix());
  const auto speed_count = limiter.getNumSpeedLimited();
  EXPECT_EQ(speed_count, 27u);
  for (int i = 0; i < 100; ++i) limiter.limit(2e-3, goal);
  EXPECT_EQ(limiter.getOutput().matrix(), goal.matrix());
  EXPECT_EQ(limiter.getNumSpeedLimited(), speed_count);
  EXPECT_EQ(limiter.getNumStepLimited(), 0u);
}

TEST(SetpointLimiter, LargeRotationTakesTheShortWayAtABoundedRate) {
  // 2.99 rad about y: every step at most 0.02 rad (dt 10 ms), 150 steps, no overshoot.
  const Eigen::Isometry3d goal = makePose(Eigen::Vector3d::Zero(), {0.0, 2.99, 0.0});
  SetpointLimiter limiter(SetpointLimits{}, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d prev = limiter.getOutput();
  int cycles = 0;
  while (!limiter.getOutput().isApprox(goal, 0.0) && cycles < 1000) {
    limiter.limit(0.01, goal);
    EXPECT_LE(calcRotationAngle(prev.linear(), limiter.getOutput().linear()), 0.02 + 1e-12);
    prev = limiter.getOutput();
    ++cycles;
  }
  EXPECT_EQ(cycles, 150);
}

TEST(SetpointLimiter, NonFiniteDesiredPoseAndBadDtKeepTheOutput) {
  const Eigen::Isometry3d start = makePose({0.1, 0.2, 0.3}, {0.0, 0.0, 0.5});
  SetpointLimiter limiter(SetpointLimits{}, start);
  Eigen::Isometry3d bad = start;
  bad.translation().x() = kNaN;
  limiter.limit(1e-3, bad);
  EXPECT_EQ(limiter.getOutput().matrix(), start.matrix());
  bad = start;
  bad.linear()(1, 2) = std::numeric_limits<double>::infinity();
  limiter.limit(1e-3, bad);
  EXPECT_EQ(limiter.getOutput().matrix(), start.matrix());
  const Eigen::Isometry3d goal = makePose({0.2, 0.2, 0.3}, {0.0, 0.0, 0.5});
  for (double dt : {0.0, -1e-3, kNaN}) limiter.limit(dt, goal);
  EXPECT_EQ(limiter.getOutput().matrix(), start.matrix());
  EXPECT_EQ(limiter.getNumRejected(), 5u);
  EXPECT_EQ(limiter.getNumStepLimited() + limiter.getNumSpeedLimited(), 0u);
  // And it carries on normally afterwards.
  limiter.limit(1e-3, goal);
  EXPECT_NEAR(limiter.getOutput().translation().x(), 0.101, 1e-12);
}

TEST(SetpointLimiter, ValidationNamesTheField) {
  const char* fields[] = {"max_step_m", "max_step_rad", "max_speed_mps", "max_speed_radps"};
  for (int i = 0; i < 4; ++i) {
    for (double bad : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()}) {
      SetpointLimits l;
      double* values[] = {&l.max_step_m, &l.max_step_rad, &l.max_speed_mps, &l.max_speed_radps};
      *values[i] = bad;
      try {
        SetpointLimiter limiter(l, Eigen::Isometry3d::Identity());
        ADD_FAILURE() << "accepted " << fields[i] << " = " << bad;
      } catch (const ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find(fields[i]), std::string::npos) << e.what();
      }
    }
  }
}

// --- StartupRamp ---

TEST(StartupRamp, DurationFormula) {
  RampParameters p;  // 0.05 m/s, 0.3 rad/s
  StartupRamp ramp(p);
  // Translation-dominated: 0.1 m -> 2 s at peak speed 0.05 m/s (rotation 0.1 rad -> 0.33 s).
  ramp.start(Eigen::Isometry3d::Identity(), makePose({0.0, 0.1, 0.0}, {0.1, 0.0, 0.0}));
  EXPECT_NEAR(ramp.getDuration_s(), 1.875 * 2.0, 1e-12);
  // Rotation-dominated: 1.2 rad -> 4 s (translation 0.01 m -> 0.2 s).
  ramp.start(Eigen::Isometry3d::Identity(), makePose({0.01, 0.0, 0.0}, {0.0, 0.0, -1.2}));
  EXPECT_NEAR(ramp.getDuration_s(), 1.875 * 4.0, 1e-12);
}

TEST(StartupRamp, StartsAtFromEndsExactlyAtToWithBoundedPeakSpeed) {
  RampParameters p;
  StartupRamp ramp(p);
  const Eigen::Isometry3d from = makePose({0.3, -0.2, 0.5}, {0.2, -0.1, 0.4});
  const Eigen::Isometry3d to = makePose({0.35, -0.1, 0.42}, {-0.3, 0.6, 0.1});
  ramp.start(from, to);
  EXPECT_TRUE(ramp.getOutput().isApprox(from, 1e-12));
  EXPECT_FALSE(ramp.isCommandComplete());
  EXPECT_EQ(ramp.getTarget().matrix(), to.matrix());
  const double T = ramp.getDuration_s();
  ASSERT_GT(T, 0.0);

  const double dt = 1e-3;
  Eigen::Isometry3d prev = ramp.update(0.0);  // no advance: still at from
  EXPECT_TRUE(prev.isApprox(from, 1e-12));
  double peak_v = 0.0, peak_w = 0.0;
  int steps = 0;
  while (!ramp.isCommandComplete() && steps < 100000) {
    const Eigen::Isometry3d& X = ramp.update(dt);
    peak_v = std::max(peak_v, (X.translation() - prev.translation()).norm() / dt);
    peak_w = std::max(peak_w, calcRotationAngle(prev.linear(), X.linear()) / dt);
    if (!ramp.isCommandComplete()) {
      EXPECT_FALSE(ramp.hasArrived(to)) << "arrived before the command completed, t " << steps * dt;
    }
    prev = X;
    ++steps;
  }
  EXPECT_NEAR(steps * dt, T, dt);
  EXPECT_EQ(ramp.getOutput().matrix(), to.matrix());  // exactly
  // A finite difference is an average speed: never above the peak, and close to it at 1 ms.
  const double distance = (to.translation() - from.translation()).norm();
  const double angle = calcRotationAngle(from.linear(), to.linear());
  const bool translation_dominates = distance / p.speed_mps > angle / p.speed_radps;
  EXPECT_LE(peak_v, p.speed_mps * (1.0 + 1e-9));
  EXPECT_LE(peak_w, p.speed_radps * (1.0 + 1e-9));
  if (translation_dominates) {
    EXPECT_GT(peak_v, 0.999 * p.speed_mps);
  } else {
    EXPECT_GT(peak_w, 0.999 * p.speed_radps);
  }
  // Stays at the target afterwards; elapsed keeps counting.
  ramp.update(1.0);
  EXPECT_EQ(ramp.getOutput().matrix(), to.matrix());
  EXPECT_NEAR(ramp.getElapsed_s(), steps * dt + 1.0, 1e-9);
}

TEST(StartupRamp, PeakSpeedEqualsTheRotationBoundWhenRotationDominates) {
  RampParameters p;
  StartupRamp ramp(p);
  const Eigen::Isometry3d to = makePose({0.01, 0.0, 0.0}, {0.0, 1.5, 0.0});
  ramp.start(Eigen::Isometry3d::Identity(), to);
  Eigen::Isometry3d prev = ramp.getOutput();
  double peak_w = 0.0, peak_v = 0.0;
  const double dt = 1e-3;
  while (!ramp.isCommandComplete()) {
    const Eigen::Isometry3d& X = ramp.update(dt);
    peak_w = std::max(peak_w, calcRotationAngle(prev.linear(), X.linear()) / dt);
    peak_v = std::max(peak_v, (X.translation() - prev.translation()).norm() / dt);
    prev = X;
  }
  EXPECT_LE(peak_w, p.speed_radps * (1.0 + 1e-9));
  EXPECT_GT(peak_w, 0.999 * p.speed_radps);
  EXPECT_LT(peak_v, p.speed_mps);
}

TEST(StartupRamp, HasArrivedNeedsTheActualPoseWithinTolerance) {
  RampParameters p;  // 2 mm, 0.01 rad
  StartupRamp ramp(p);
  const Eigen::Isometry3d to = makePose({0.0, 0.0, 0.02}, {0.0, 0.0, 0.1});
  ramp.start(Eigen::Isometry3d::Identity(), to);
  EXPECT_FALSE(ramp.hasArrived(to));  // the command has not finished
  while (!ramp.isCommandComplete()) ramp.update(1e-3);
  EXPECT_TRUE(ramp.hasArrived(to));
  Eigen::Isometry3d actual = to;
  actual.translation().x() += 0.0019;
  EXPECT_TRUE(ramp.hasArrived(actual));
  actual.translation().x() += 0.0002;  // 2.1 mm off
  EXPECT_FALSE(ramp.hasArrived(actual));
  actual = to;
  actual.linear() = to.linear() * calcRotationMatrix({0.0, 0.009, 0.0});
  EXPECT_TRUE(ramp.hasArrived(actual));
  actual.linear() = to.linear() * calcRotationMatrix({0.0, 0.011, 0.0});
  EXPECT_FALSE(ramp.hasArrived(actual));
  actual = to;
  actual.translation().y() = kNaN;
  EXPECT_FALSE(ramp.hasArrived(actual));
}

TEST(StartupRamp, ZeroDistanceCompletesImmediately) {
  StartupRamp ramp(RampParameters{});
  const Eigen::Isometry3d X = makePose({0.1, 0.2, 0.3}, {0.4, 0.5, 0.6});
  ramp.start(X, X);
  EXPECT_EQ(ramp.getDuration_s(), 0.0);
  EXPECT_TRUE(ramp.isCommandComplete());
  EXPECT_TRUE(ramp.hasArrived(X));
  EXPECT_EQ(ramp.update(1e-3).matrix(), X.matrix());
}

TEST(StartupRamp, NotStartedOrNonFiniteIsNeverComplete) {
  StartupRamp ramp(RampParameters{});
  EXPECT_FALSE(ramp.isCommandComplete());
  EXPECT_FALSE(ramp.hasArrived(Eigen::Isometry3d::Identity()));
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().z() = kNaN;
  ramp.start(Eigen::Isometry3d::Identity(), bad);
  ramp.update(10.0);
  EXPECT_FALSE(ramp.isCommandComplete());
  EXPECT_TRUE(ramp.getOutput().matrix().allFinite());
}

TEST(StartupRamp, ValidationNamesTheField) {
  const char* fields[] = {"speed_mps", "speed_radps", "tolerance_m", "tolerance_rad"};
  for (int i = 0; i < 4; ++i) {
    for (double bad : {0.0, -1.0, kNaN, std::numeric_limits<double>::infinity()}) {
      RampParameters p;
      double* values[] = {&p.speed_mps, &p.speed_radps, &p.tolerance_m, &p.tolerance_rad};
      *values[i] = bad;
      try {
        StartupRamp ramp(p);
        ADD_FAILURE() << "accepted " << fields[i] << " = " << bad;
      } catch (const ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find(fields[i]), std::string::npos) << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace haptictwin
