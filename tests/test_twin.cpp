// The Twin: adapter + engine in one step(), input refusal, signs and frames seen from the haptic
// robot, and damping that does not depend on the loop rate.
#include <gtest/gtest.h>

#include <iomanip>

#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

std::shared_ptr<const RobotModel> panda() {
  return std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
}
Eigen::VectorXd pandaHome(const RobotModel& m) {
  return getHomeConfiguration(getBuiltinModel("panda"), m);
}

TwinPlacement somePlacement() {
  TwinPlacement p;
  p.X_HR.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  p.X_HR.translation() << 0.4, -0.1, 0.2;
  p.X_EF.translation() << 0, 0, 0.05;
  return p;
}

TEST(Twin, StepIsAdapterThenEngineThenSetpoint) {
  auto model = panda();
  const TwinPlacement placement = somePlacement();
  Twin twin(model, TwinParameters{}, placement, pandaHome(*model));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  engine->setState(0.0, pandaHome(*model), Eigen::VectorXd::Zero(model->getNumJoints()));
  ScriptedWrench script;
  for (int k = 0; k < 500; ++k) {
    const Vector6d w_F_H = script.calcWrench_F_H(k * 1e-3);
    const Vector6d w_E_R = calcWrench_E_R(w_F_H, placement.X_HR, engine->getX_RE(), placement.X_EF);
    engine->step(1e-3, w_E_R);
    const Eigen::Isometry3d& X_HF = twin.step(1e-3, w_F_H);
    ASSERT_EQ(twin.getLastStepStatus(), StepStatus::kOk);
    ASSERT_EQ((twin.getQ() - engine->getQ()).norm(), 0.0) << "step " << k;
    ASSERT_TRUE(
        X_HF.isApprox(calcX_HF_setpoint(placement.X_HR, engine->getX_RE(), placement.X_EF), 1e-15));
  }
}

TEST(Twin, StartsAtRestWithTheSetpointOfItsInitialPose) {
  auto model = panda();
  const TwinPlacement placement = somePlacement();
  Twin twin(model, TwinParameters{}, placement, pandaHome(*model));
  EXPECT_TRUE(twin.getX_HF_setpoint().isApprox(
      placement.X_HR * model->calcX_RE(pandaHome(*model)) * placement.X_EF, 1e-12));
  EXPECT_EQ(twin.getQd().norm(), 0.0);
}

TEST(Twin, PushingTheHandleMovesTheSetpointThatWayInH) {
  // Whatever the placement, a force along +x of H moves the flange setpoint along +x of H.
  auto model = panda();
  for (double yaw : {0.0, M_PI / 2, 2.5}) {
    TwinPlacement placement = somePlacement();
    placement.X_HR.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    Twin twin(model, TwinParameters{}, placement, pandaHome(*model));
    const Eigen::Vector3d start = twin.getX_HF_setpoint().translation();
    Vector6d push = Vector6d::Zero();
    push[0] = 20.0;
    for (int k = 0; k < 200; ++k) twin.step(1e-3, push);
    const Eigen::Vector3d moved = twin.getX_HF_setpoint().translation() - start;
    EXPECT_GT(moved.x(), 0.9 * moved.norm()) << "yaw " << yaw << ": " << moved.transpose();
    EXPECT_GT(moved.norm(), 1e-3);
  }
}

TEST(Twin, RefusesNonFiniteAndAbsurdWrenchesAndBadTimeSteps) {
  auto model = panda();
  Twin twin(model, TwinParameters{}, TwinPlacement{}, pandaHome(*model));
  Vector6d push = Vector6d::Zero();
  push[1] = 20.0;
  for (int k = 0; k < 100; ++k) twin.step(1e-3, push);
  const Eigen::VectorXd qd = twin.getQd();

  Vector6d nan = push;
  nan[4] = std::nan("");
  twin.step(1e-3, nan);
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kWrenchNotFinite);
  EXPECT_EQ(twin.getWrench_E_R().norm(), 0.0);
  EXPECT_TRUE(twin.getQ().allFinite());

  Vector6d absurd = Vector6d::Zero();
  absurd[0] = 1e6;
  twin.step(1e-3, absurd);
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kWrenchAbsurd);
  EXPECT_LT(twin.getQd().norm(), qd.norm());  // coasting under damping, not driven by 1e6 N

  const double t = twin.getTime();
  const Eigen::VectorXd q = twin.getQ();
  for (double dt : {0.0, -1e-3, std::nan(""), 1.0}) {
    twin.step(dt, push);
    EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kBadTimeStep) << dt;
    EXPECT_EQ(twin.getTime(), t);
    EXPECT_EQ((twin.getQ() - q).norm(), 0.0);
  }
  EXPECT_EQ(twin.getNumRefusedSteps(), 6u);
  twin.step(1e-3, push);
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kOk);
}

TEST(Twin, RefusesAPlacementBeyondItsBoundNamingIt) {
  auto model = panda();
  TwinPlacement far;
  far.X_EF.translation() << 0, 2 * kMaxPlacementTranslation_m, 0;
  try {
    Twin twin(model, TwinParameters{}, far, pandaHome(*model));
    FAIL() << "a placement 2e6 m away was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("X_EF is 2e+06 m from its origin"), std::string::npos)
        << e.what();
  }
  far.X_EF.translation() << 0, kMaxPlacementTranslation_m, 0;  // the bound itself is accepted
  EXPECT_NO_THROW(Twin(model, TwinParameters{}, far, pandaHome(*model)));
}

// The largest force whose norm is finite, on the longest moment arm a Twin accepts: the wrench
// at E stays finite (the invariant before Engine::step holds; in a checking build a violation
// aborts). Beyond it the norm overflows and the force is refused as absurd.
TEST(Twin, TheLargestForceOnTheLongestArmStaysFiniteAtE) {
  auto model = panda();
  TwinParameters params;
  params.max_force_N = 1e308;
  TwinPlacement arm;
  arm.X_EF.translation() << 0, 0, kMaxPlacementTranslation_m;
  Twin twin(model, params, arm, pandaHome(*model));
  Vector6d huge = Vector6d::Zero();
  huge[0] = 1e154;  // |f|^2 = 1e308, finite
  twin.step(1e-3, huge);
  EXPECT_NE(twin.getLastStepStatus(), StepStatus::kWrenchAbsurd);
  EXPECT_TRUE(twin.getWrench_E_R().allFinite()) << twin.getWrench_E_R().transpose();
  Twin fresh(model, params, arm, pandaHome(*model));
  huge[0] = 1e155;  // |f|^2 overflows: refused
  fresh.step(1e-3, huge);
  EXPECT_EQ(fresh.getLastStepStatus(), StepStatus::kWrenchAbsurd);
  EXPECT_TRUE(fresh.getQ().allFinite());
}

TEST(Twin, TrajectoryDoesNotDependOnTheLoopRate) {
  // Damping is per second: at 1 kHz and 4 kHz the same operator wrench gives the same motion,
  // up to the stepper's first-order error.
  auto model = panda();
  ScriptedWrench script;
  auto run = [&](double dt) {
    Twin twin(model, TwinParameters{}, TwinPlacement{}, pandaHome(*model));
    const int steps = static_cast<int>(std::lround(2.0 / dt));
    for (int k = 0; k < steps; ++k) twin.step(dt, script.calcWrench_F_H(k * dt));
    return Eigen::VectorXd(twin.getQ());
  };
  const Eigen::VectorXd q1 = run(1e-3), q4 = run(2.5e-4), q16 = run(6.25e-5);
  const double e1 = (q1 - q16).cwiseAbs().maxCoeff(), e4 = (q4 - q16).cwiseAbs().maxCoeff();
  EXPECT_LT(e1, 5e-3);
  EXPECT_GT(e1 / e4, 2.5);  // first order: 4x smaller step, ~4x smaller error
}

TEST(Twin, EngineNames) {
  EXPECT_EQ(parseEngineKind("simbody"), EngineKind::kSimbody);
  EXPECT_EQ(parseEngineKind("reference"), EngineKind::kReference);
  EXPECT_STREQ(toString(EngineKind::kReference), "reference");
  EXPECT_THROW(parseEngineKind("bullet"), std::invalid_argument);
  try {  // a name from a file is echoed escaped (fuzz_manifest found it raw)
    parseEngineKind("ref\xd9\x1b");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'ref\\xd9\\x1b'"), std::string::npos) << e.what();
  }
}

TEST(Twin, RunsOnTheReferenceEngineAndAgreesWithSimbody) {
  auto model = panda();
  Twin simbody(model, TwinParameters{}, somePlacement(), pandaHome(*model));
  Twin reference(model, TwinParameters{}, somePlacement(), pandaHome(*model), OutOfLimits::kReject,
                 EngineKind::kReference);
  EXPECT_STREQ(reference.getEngine().getName(), "reference");
  ScriptedWrench script;
  for (int k = 0; k < 1000; ++k) {
    simbody.step(1e-3, script.calcWrench_F_H(k * 1e-3));
    reference.step(1e-3, script.calcWrench_F_H(k * 1e-3));
  }
  // 1 s of the tour: the first-order difference of the Simbody step (docs/validation.md).
  EXPECT_LT((simbody.getX_HF_setpoint().translation() - reference.getX_HF_setpoint().translation())
                .norm(),
            1e-3);
}

// Both engines' clock is Kahan-summed (src/engine/kahan_clock.hpp): 10000 steps of 1 ms read
// 10 s exactly, where a plain sum of 1e-3 drifts by about 1e-12 s.
TEST(Twin, TenThousandStepsOf1msRead10sExactlyOnBothEngines) {
  auto model = panda();
  for (EngineKind kind : {EngineKind::kSimbody, EngineKind::kReference}) {
    Twin twin(model, TwinParameters{}, somePlacement(), pandaHome(*model), OutOfLimits::kReject,
              kind);
    for (int k = 0; k < 10000; ++k) twin.step(1e-3, Vector6d::Zero());
    EXPECT_EQ(twin.getTime(), 10.0)
        << toString(kind) << ": " << std::setprecision(17) << twin.getTime() << " s";
  }
}

// EngineOptions carry the Simbody engine's settings through the Twin: with Simbody's own
// SemiExplicitEulerTimeStepper the twin follows the same trajectory as with our StopStepper
// (test_stop_stepper: 2e-10 rad), and it is Simbody's stepper that runs, since it allocates on
// every step where ours never does.
TEST(Twin, RunsSimbodysOwnStepperWhenTheEngineOptionsSaySo) {
  auto model = panda();
  EngineOptions semi_explicit_euler(EngineKind::kSimbody);
  semi_explicit_euler.simbody.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
  Twin ours(model, TwinParameters{}, somePlacement(), pandaHome(*model));
  Twin simbodys(model, TwinParameters{}, somePlacement(), pandaHome(*model), OutOfLimits::kReject,
                semi_explicit_euler);
  ScriptedWrench script;
  std::uint64_t ours_allocations = 0, simbodys_allocations = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vector6d w = script.calcWrench_F_H(k * 1e-3);
    std::uint64_t before = getAllocationCount();
    ours.step(1e-3, w);
    ours_allocations += getAllocationCount() - before;
    before = getAllocationCount();
    simbodys.step(1e-3, w);
    simbodys_allocations += getAllocationCount() - before;
    ASSERT_EQ(simbodys.getLastStepStatus(), StepStatus::kOk) << "step " << k;
  }
  EXPECT_LT((ours.getQ() - simbodys.getQ()).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_EQ(ours_allocations, 0u);
  EXPECT_GE(simbodys_allocations, 1000u) << "Simbody's stepper allocates on every step";

  // The settings reach makeSimbodyEngine, which checks them.
  EngineOptions no_iterations;
  no_iterations.simbody.pgs_max_iterations = 0;
  EXPECT_THROW(Twin(model, TwinParameters{}, somePlacement(), pandaHome(*model),
                    OutOfLimits::kReject, no_iterations),
               ParameterError);
}

}  // namespace
}  // namespace haptictwin
