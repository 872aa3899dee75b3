// Heap allocations in the per-cycle path. Ours: none (adapter, input checks, recording).
// Simbody's stepper allocates on its own (the benchmarks issue works on that); here we check
// that the count per step does not grow over a long steady run with stops engaged.
#include <gtest/gtest.h>

#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/engine.hpp"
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

TEST(Allocations, PerStepCountDoesNotGrowOverALongSteadyRun) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  Twin twin(model, TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *model));
  // A constant push that drives several joints into their limits and holds them there.
  Vector6d push;
  push << 40, 0, -40, 0, 3, 0;
  for (int k = 0; k < 3000; ++k) twin.step(1e-3, push);
  int engaged = 0;
  for (LimitState s : twin.getLimitStates()) engaged += s != LimitState::kFree;
  ASSERT_GE(engaged, 1) << "the scenario must engage stops";

  std::vector<std::uint64_t> per_window;
  for (int window = 0; window < 10; ++window) {
    const std::uint64_t before = getAllocationCount();
    for (int k = 0; k < 2000; ++k) twin.step(1e-3, push);
    per_window.push_back(getAllocationCount() - before);
  }
  const double first = per_window.front() / 2000.0, last = per_window.back() / 2000.0;
  std::cout << "[ alloc    ] Simbody stepper, " << engaged << " stops engaged: " << first
            << " allocations/step in the first window, " << last << " in the last\n";
  for (std::uint64_t w : per_window) EXPECT_LE(w, per_window.front());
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
