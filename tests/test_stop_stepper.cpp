// Our StopStepper against Simbody's SemiExplicitEulerTimeStepper (PGS at 1e-13):
// the same physics, so the same trajectories, through free motion, impacts, held stops and
// releases, on every built-in model and from random states pressed into several stops at once.
#include <gtest/gtest.h>

#include <random>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

SimbodySolverOptions semiExplicitEuler() {
  SimbodySolverOptions o;
  o.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
  return o;
}

class StopStepperVsSimbody : public ::testing::TestWithParam<std::string> {};

TEST_P(StopStepperVsSimbody, SameTrajectoryThroughImpactsHoldsAndReleases) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(GetParam()));
  const int n = model->getNumJoints();
  auto ours = makeSimbodyEngine(model, TwinParameters{});
  auto theirs = makeSimbodyEngine(model, TwinParameters{}, semiExplicitEuler());
  const Eigen::VectorXd home = getHomeConfiguration(getBuiltinModel(GetParam()), *model);
  ours->setState(0.0, home, Eigen::VectorXd::Zero(n));
  theirs->setState(0.0, home, Eigen::VectorXd::Zero(n));
  std::vector<Vector6d> pushes(3);
  pushes[0] << 40, 0, -40, 0, 3, 0;
  pushes[1] << -40, 30, 40, 2, -3, 1;
  pushes[2] << 0, -40, 20, -3, 0, -2;
  double worst_q = 0.0, worst_qd = 0.0;
  int arrivals = 0, held = 0;
  std::vector<LimitState> before = theirs->getLimitStates();
  for (int k = 0; k < 9000; ++k) {
    const Vector6d& w = pushes[static_cast<size_t>((k / 1500) % 3)];
    ours->step(1e-3, w);
    theirs->step(1e-3, w);
    worst_q = std::max(worst_q, (ours->getQ() - theirs->getQ()).cwiseAbs().maxCoeff());
    worst_qd = std::max(worst_qd, (ours->getQd() - theirs->getQd()).cwiseAbs().maxCoeff());
    const std::vector<LimitState>& now = theirs->getLimitStates();
    bool any = false;
    for (size_t i = 0; i < now.size(); ++i) {
      arrivals += now[i] != LimitState::kFree && before[i] == LimitState::kFree;
      any = any || now[i] != LimitState::kFree;
      before[i] = now[i];
    }
    held += any;
    EXPECT_EQ(ours->getLimitStates(), now) << "step " << k;
    if (HasFailure()) break;
  }
  std::cout << "[ stepper  ] " << GetParam() << ": " << arrivals << " stop arrivals, " << held
            << " steps with a stop held; max |dq| " << worst_q << ", max |dqd| " << worst_qd
            << "\n";
  ASSERT_GE(arrivals, 2);
  ASSERT_GE(held, 1000);
  EXPECT_LT(worst_q, 1e-8);
  EXPECT_LT(worst_qd, 1e-6);
  EXPECT_EQ(ours->getNumFailedSteps(), 0u);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, StopStepperVsSimbody,
                         ::testing::ValuesIn(listBuiltinModels()));

// One step from random states with one to four joints on a stop and moving into it: the
// impact and the step's constraint impulse give the same velocities as Simbody's stepper.
TEST(StopStepperVsSimbody, SameImpactsFromRandomMultiStopStates) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  const int n = model->getNumJoints();
  auto ours = makeSimbodyEngine(model, TwinParameters{});
  auto theirs = makeSimbodyEngine(model, TwinParameters{}, semiExplicitEuler());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    Eigen::VectorXd q = test::randomConfiguration(*model, rng);
    Eigen::VectorXd qd(n);
    for (int i = 0; i < n; ++i) qd[i] = 4.0 * u(rng) - 2.0;
    for (int c = 0; c < 1 + k % 4; ++c) {
      const int i = static_cast<int>(u(rng) * n) % n;
      const bool upper = u(rng) < 0.5;
      q[i] = upper ? model->getJoint(i).upper : model->getJoint(i).lower;
      qd[i] = (upper ? 1.0 : -1.0) * (0.1 + 1.9 * u(rng));
    }
    Vector6d w;
    for (int c = 0; c < 6; ++c) w[c] = 40.0 * u(rng) - 20.0;
    ours->setState(0.0, q, qd);
    theirs->setState(0.0, q, qd);
    ours->step(1e-3, w);
    theirs->step(1e-3, w);
    worst = std::max(worst, (ours->getQd() - theirs->getQd()).cwiseAbs().maxCoeff());
  }
  std::cout << "[ stepper  ] 500 random multi-stop impacts: max |dqd| " << worst << " rad/s\n";
  EXPECT_LT(worst, 1e-7);
}

}  // namespace
}  // namespace haptictwin
