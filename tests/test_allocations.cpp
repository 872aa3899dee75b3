// Heap allocations in the per-cycle path: none (adapter, input checks, recording, both engines'
// steps). Simbody's own SemiExplicitEulerTimeStepper allocates on every step; the product
// steps with our StopStepper instead (docs/performance.md).
#include <gtest/gtest.h>

#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

TEST(Allocations, AdapterScriptAndRecorderAllocateNothing) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *model));
  TrajectoryRecorder recorder(*model, 1000);
  ScriptedWrench script;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0.1, 0.2, 0.3;
  Vector6d sum = Vector6d::Zero();
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 1000; ++k) {
    const Vector6d w = script.calcWrench_F_H(k * 1e-3);
    sum += calcWrench_E_R(w, X, X, X);
    const Eigen::Isometry3d X_HF = calcX_HF_setpoint(X, X, X);
    sum[0] += X_HF.translation().x();
    recorder.record(twin, w);
  }
  recorder.record(twin, sum);  // full: dropped, still no allocation
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_EQ(recorder.getNumDropped(), 1u);
}

TEST(Allocations, RefusedInputsAllocateNothing) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  Twin twin(model, TwinParameters{}, TwinPlacement{});
  Vector6d bad = Vector6d::Zero();
  bad[0] = std::nan("");
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 100; ++k) twin.step(-1.0, Vector6d::Zero());
  EXPECT_EQ(getAllocationCount() - before, 0u);
}

// The Simbody engine's step (our StopStepper) allocates nothing, on every built-in
// model: in free motion, at impacts and with stops engaged, through a whole session of pushes
// that drive joints into their limits and pull them out again, from the first step on.
class SimbodyStepAllocations : public ::testing::TestWithParam<std::string> {};

TEST_P(SimbodyStepAllocations, NoneInFreeMotionImpactsAndEngagedStops) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(GetParam()));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  engine->setState(0.0, getHomeConfiguration(getBuiltinModel(GetParam()), *model),
                   Eigen::VectorXd::Zero(model->getNumJoints()));
  std::vector<Vector6d> pushes(4);
  pushes[0] << 40, 0, -40, 0, 3, 0;
  pushes[1] << -40, 30, 40, 2, -3, 1;
  pushes[2] << 0, -40, 20, -3, 0, -2;
  pushes[3] << 20, 20, 20, 1, 1, 1;
  int steps_engaged = 0, impacts = 0;
  std::uint64_t allocations = 0;
  std::vector<LimitState> previous = engine->getLimitStates();
  for (int k = 0; k < 16000; ++k) {
    const Vector6d& w = pushes[static_cast<size_t>((k / 2000) % 4)];
    const std::uint64_t before = getAllocationCount();
    engine->step(1e-3, w);
    allocations += getAllocationCount() - before;
    const std::vector<LimitState>& now = engine->getLimitStates();
    bool engaged = false;
    for (size_t i = 0; i < now.size(); ++i) {
      engaged = engaged || now[i] != LimitState::kFree;
      impacts += now[i] != LimitState::kFree && previous[i] == LimitState::kFree;
      previous[i] = now[i];
    }
    steps_engaged += engaged;
  }
  std::cout << "[ alloc    ] " << GetParam() << ": " << allocations
            << " allocations in 16000 steps, " << steps_engaged << " of them with a stop engaged, "
            << impacts << " stop arrivals\n";
  ASSERT_GE(steps_engaged, 1000) << "the scenario must engage stops";
  ASSERT_GE(impacts, 2) << "the scenario must reach stops more than once";
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(engine->getNumFailedSteps(), 0u);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, SimbodyStepAllocations,
                         ::testing::ValuesIn(listBuiltinModels()));

TEST(Allocations, TwinStepWithTheSimbodyEngineAllocatesNothing) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *model));
  Vector6d push;
  push << 40, 0, -40, 0, 3, 0;
  const std::uint64_t before = getAllocationCount();  // from the very first step
  for (int k = 0; k < 3000; ++k) twin.step(1e-3, push);
  EXPECT_EQ(getAllocationCount() - before, 0u);
}

}  // namespace
}  // namespace haptictwin

namespace haptictwin {
namespace {

TEST(Allocations, ReferenceEngineStepAllocatesNothing) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  auto engine = makeReferenceEngine(model, TwinParameters{});
  engine->setState(0.0, getHomeConfiguration(getBuiltinModel("panda"), *model),
                   Eigen::VectorXd::Zero(model->getNumJoints()));
  Vector6d push;
  push << 40, 0, -40, 0, 3, 0;
  for (int k = 0; k < 3000; ++k) engine->step(1e-3, push);  // into the limits
  int engaged = 0;
  for (LimitState s : engine->getLimitStates()) engaged += s != LimitState::kFree;
  ASSERT_GE(engaged, 1);
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 2000; ++k) engine->step(1e-3, push);
  EXPECT_EQ(getAllocationCount() - before, 0u);
}

}  // namespace
}  // namespace haptictwin
