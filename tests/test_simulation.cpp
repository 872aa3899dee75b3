// The simulated haptic robot and operator on their own.
#include <gtest/gtest.h>

#include <cmath>

#include "haptictwin/errors.hpp"
#include "haptictwin/sim/rotation_math.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

TEST(SimulatedHapticRobot, HoldsOffForTheDelayThenTracksASecondOrderStep) {
  HapticRobotParameters p;
  p.natural_frequency_hz = 10.0;
  p.damping_ratio = 1.0;
  p.transport_delay_ms = 4.0;
  SimulatedHapticRobot robot(p, 1e-3, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() << 0.01, 0, 0;
  for (int k = 0; k < 4; ++k) {
    robot.step(target);
    EXPECT_EQ(robot.getX_HF().translation().x(), 0.0) << "moved before the 4 ms delay, step " << k;
  }
  robot.step(target);
  EXPECT_GT(robot.getX_HF().translation().x(), 0.0);
  // Critically damped 10 Hz: within 1 % after about 6.6 / wn = 105 ms (plus the delay); no
  // overshoot.
  double max_x = 0.0;
  for (int k = 0; k < 300; ++k) {
    robot.step(target);
    max_x = std::max(max_x, robot.getX_HF().translation().x());
  }
  EXPECT_NEAR(robot.getX_HF().translation().x(), 0.01, 1e-4);
  EXPECT_LT(max_x, 0.01 * 1.005);
}

TEST(SimulatedHapticRobot, TracksOrientation) {
  SimulatedHapticRobot robot(HapticRobotParameters{}, 1e-3, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = calcRotationMatrix(Eigen::Vector3d(0.2, -0.1, 0.3));
  for (int k = 0; k < 1000; ++k) robot.step(target);
  EXPECT_LT(calcRotationAngle(robot.getX_HF().linear(), target.linear()), 1e-4);
}

TEST(SimulatedHapticRobot, SensorAddsBiasAndNoiseOfTheGivenSigma) {
  HapticRobotParameters p;
  p.noise_force_N = 0.5;
  p.noise_moment_Nm = 0.05;
  p.bias << 1, -2, 3, 0.1, 0.2, -0.3;
  SimulatedHapticRobot robot(p, 1e-3, Eigen::Isometry3d::Identity());
  Vector6d applied;
  applied << 10, 0, 0, 0, 1, 0;
  Vector6d sum = Vector6d::Zero(), sum_sq = Vector6d::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Vector6d e = robot.measure(applied) - applied - p.bias;
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? 0.5 : 0.05;
    EXPECT_NEAR(sum[i] / n, 0.0, 5 * sigma / std::sqrt(n));  // mean: 5 standard errors
    EXPECT_NEAR(std::sqrt(sum_sq[i] / n), sigma, 0.03 * sigma);
  }
}

TEST(SimulatedHapticRobot, RejectsBadParameters) {
  HapticRobotParameters p;
  p.natural_frequency_hz = 0.0;
  EXPECT_THROW(SimulatedHapticRobot(p, 1e-3, Eigen::Isometry3d::Identity()), ParameterError);
  p = HapticRobotParameters{};
  p.transport_delay_ms = -1.0;
  EXPECT_THROW(SimulatedHapticRobot(p, 1e-3, Eigen::Isometry3d::Identity()), ParameterError);
}

TEST(SimulatedOperator, SpringDamperSaturatesAtTheLimits) {
  OperatorParameters p;
  p.max_force_N = 10.0;
  p.max_moment_Nm = 1.0;
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() << 1.0, 0, 0;  // 300 N unsaturated
  target.linear() = calcRotationMatrix(Eigen::Vector3d(0, 0, 1.0));
  SimulatedOperator hand(p, OperatorTarget::waypoints({{0.0, target}}));
  const Vector6d w = hand.calcWrench_F_H(0.0, Eigen::Isometry3d::Identity(), Vector6d::Zero());
  EXPECT_NEAR(w.head<3>().norm(), 10.0, 1e-12);
  EXPECT_GT(w[0], 9.99);
  EXPECT_NEAR(w.tail<3>().norm(), 1.0, 1e-12);
  EXPECT_GT(w[5], 0.99);
  // Unsaturated: f = K e - D v.
  OperatorParameters free;
  SimulatedOperator soft(free, OperatorTarget::waypoints({{0.0, Eigen::Isometry3d::Identity()}}));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0.01, 0, 0;
  Vector6d v = Vector6d::Zero();
  v[1] = 0.1;
  const Vector6d w2 = soft.calcWrench_F_H(0.0, X, v);
  EXPECT_NEAR(w2[0], -free.stiffness_Npm * 0.01, 1e-12);
  EXPECT_NEAR(w2[1], -free.damping_Nspm * 0.1, 1e-12);
}

// README and --help describe `push` so: not a constant wrench, but faded in over 0.5 s (half
// at 0.25 s) and released at release_time_s.
TEST(ScriptedWrench, PushFadesInOverHalfASecondAndEndsAtTheRelease) {
  ScriptedWrench push;
  push.kind = WrenchProfileKind::kPush;
  push.push << 0, 30, 0, 0, 0, 3;
  push.release_time_s = 1.6;
  EXPECT_EQ(push.calcWrench_F_H(0.0).norm(), 0.0);
  EXPECT_NEAR(push.calcWrench_F_H(0.25)[1], 15.0, 1e-12);
  EXPECT_LT(push.calcWrench_F_H(0.4)[1], 30.0);
  EXPECT_EQ(push.calcWrench_F_H(0.5), push.push);
  EXPECT_EQ(push.calcWrench_F_H(1.599), push.push);
  EXPECT_EQ(push.calcWrench_F_H(1.6).norm(), 0.0);
}

TEST(SimulatedOperator, WaypointsInterpolateAndReleaseStopsTheHand) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a;
  b.translation() << 0.2, 0, 0;
  OperatorParameters p;
  p.release_time_s = 3.0;
  SimulatedOperator hand(p, OperatorTarget::waypoints({{1.0, a}, {2.0, b}}));
  EXPECT_NEAR(hand.getTarget().calcTarget(1.5).translation().x(), 0.1, 1e-15);
  EXPECT_NEAR(hand.getTarget().calcTarget(0.0).translation().x(), 0.0, 1e-15);
  EXPECT_NEAR(hand.getTarget().calcTarget(9.0).translation().x(), 0.2, 1e-15);
  EXPECT_GT(hand.calcWrench_F_H(2.5, a, Vector6d::Zero()).norm(), 1.0);
  EXPECT_EQ(hand.calcWrench_F_H(3.0, a, Vector6d::Zero()).norm(), 0.0);
  EXPECT_THROW(OperatorTarget::waypoints({{1.0, a}, {1.0, b}}), std::invalid_argument);
}

TEST(SimulatedOperator, RandomMotionIsSmoothBoundedAndReproducible) {
  const Eigen::Isometry3d c = Eigen::Isometry3d::Identity();
  const OperatorTarget t1 = OperatorTarget::randomMotion(c, 0.1, 0.2, 0.5, 3);
  const OperatorTarget t2 = OperatorTarget::randomMotion(c, 0.1, 0.2, 0.5, 3);
  double max_dev = 0.0, max_step = 0.0;
  Eigen::Vector3d prev = t1.calcTarget(0.0).translation();
  EXPECT_LT(prev.norm(), 1e-15);  // starts at the centre
  for (int k = 1; k < 60000; ++k) {
    const Eigen::Vector3d p = t1.calcTarget(k * 1e-3).translation();
    EXPECT_EQ(p, t2.calcTarget(k * 1e-3).translation());
    for (int i = 0; i < 3; ++i) max_dev = std::max(max_dev, std::abs(p[i]));
    max_step = std::max(max_step, (p - prev).norm());
    prev = p;
  }
  EXPECT_LE(max_dev, 0.2 + 1e-12);  // each term's offset is bounded by twice its amplitude
  EXPECT_GT(max_dev, 0.02);
  EXPECT_LT(max_step, 0.2 * 2 * M_PI * 0.5 * 1e-3 * 1.8);  // speed bound: sum a_k w_k
}

TEST(SimulatedOperator, StepsAllocateNothing) {
  SimulatedHapticRobot robot(HapticRobotParameters{}, 1e-3, Eigen::Isometry3d::Identity());
  SimulatedOperator hand(
      OperatorParameters{},
      OperatorTarget::randomMotion(Eigen::Isometry3d::Identity(), 0.1, 0.2, 0.5, 1));
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 1000; ++k) {
    const Vector6d w = hand.calcWrench_F_H(k * 1e-3, robot.getX_HF(), robot.getVelocity_F_H());
    robot.measure(w);
    robot.step(hand.getTarget().calcTarget(k * 1e-3));
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
}

}  // namespace
}  // namespace haptictwin
