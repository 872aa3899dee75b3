// The apps' session loop (session_loop.hpp): every step in order, its result recorded, progress
// counted to the last step, and the felt-mass sampling kept out of the per-step allocation count
// that haptictwin-run reports.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "session_loop.hpp"

using namespace haptictwin;

namespace {

Twin scaraAtHome() {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  return Twin(model, TwinParameters{}, TwinPlacement{},
              getHomeConfiguration(getBuiltinModel("scara"), *model));
}

}  // namespace

TEST(SessionLoop, StepsInOrderCountsProgressAndLeavesTheFeltMassOutOfTheAllocations) {
  Twin twin = scaraAtHome();
  SessionSummary summary(twin);
  app::FailedStepWatch failures(twin);
  std::atomic<std::uint64_t> steps_done{0};
  app::SessionLoopOptions options;
  options.steps_done = &steps_done;
  options.count_allocations = &getAllocationCount;
  app::SessionLoop loop(twin, summary, failures, options);
  const std::size_t steps = 2500;  // not a multiple of the progress stride (1024)
  const double dt_s = 1e-3;
  std::vector<std::size_t> stepped, recorded;
  stepped.reserve(steps);
  recorded.reserve(steps);
  Vector6d push = Vector6d::Zero();
  push[0] = 5.0;
  loop.run(
      steps, dt_s,
      [&](std::size_t k) {
        const double t = twin.getTime();
        twin.step(dt_s, push);
        stepped.push_back(k);
        return t;
      },
      [&](std::size_t k) { recorded.push_back(k); });
  ASSERT_EQ(stepped.size(), steps);
  ASSERT_EQ(recorded.size(), steps);
  for (std::size_t k = 0; k < steps; ++k) {
    EXPECT_EQ(stepped[k], k);
    EXPECT_EQ(recorded[k], k);
  }
  EXPECT_EQ(steps_done.load(), steps);
  EXPECT_EQ(summary.getNumSteps(), steps);
  // The felt mass was sampled (it allocates), and none of that is counted as the step's.
  SessionSummary probe(twin);  // constructed first: its own allocations are not the sampling's
  for (std::uint64_t k = 0; k < SessionSummary::kFeltMassSampleSteps; ++k)
    probe.add(twin);  // a sampled step
  const std::uint64_t before = getAllocationCount();
  probe.sampleFeltMass(twin);
  EXPECT_GT(getAllocationCount() - before, 0u) << "sampling no longer allocates: test it otherwise";
  EXPECT_EQ(loop.getStepAllocations(), 0u);
  EXPECT_GE(loop.getWallTime_s(), 0.0);
}

// The count is of the steps alone and of the stepping thread: a step that allocates is counted
// (so a 0 elsewhere is measured, not a default), the recording's allocations and another
// thread's are not; the summary writes the figure, or null with the reason.
TEST(SessionLoop, CountsTheAllocationsOfTheStepsOnTheSteppingThreadOnly) {
  Twin twin = scaraAtHome();
  SessionSummary summary(twin);
  app::FailedStepWatch failures(twin);
  app::SessionLoop loop(twin, summary, failures);  // the default: this thread's counter
  const std::size_t steps = 200;
  std::vector<std::unique_ptr<int>> held;
  held.reserve(2 * steps);
  std::vector<std::unique_ptr<int>> others;  // what another thread allocates in each step
  others.reserve(steps);
  loop.run(
      steps, 1e-3,
      [&](std::size_t k) {
        const double t = twin.getTime();
        twin.step(1e-3, Vector6d::Zero());
        if (k % 2 == 0) held.push_back(std::make_unique<int>(1));  // one in every other step
        std::thread([&] { others.push_back(std::make_unique<int>(2)); }).join();  // not ours
        return t;
      },
      [&](std::size_t) { held.push_back(std::make_unique<int>(3)); });  // the recording's
  // std::thread allocates its state on this thread: one allocation per step besides ours.
  EXPECT_EQ(loop.getStepAllocations(), steps / 2 + steps);
  const Json j = summary.toJson();
  EXPECT_DOUBLE_EQ(j.at("allocations_per_step").get<double>(), 1.5);
  EXPECT_FALSE(j.contains("allocations_not_measured"));

  SessionSummary unmeasured(twin);  // no one counted
  unmeasured.add(twin);
  const Json u = unmeasured.toJson();
  EXPECT_TRUE(u.at("allocations_per_step").is_null());
  EXPECT_EQ(u.at("allocations_not_measured"), SessionSummary::kAllocationsNotCounted);
  std::ostringstream text;
  unmeasured.printAllocationText(text);
  EXPECT_EQ(text.str(), std::string("heap       allocations per step not measured: ") +
                            SessionSummary::kAllocationsNotCounted + "\n");
}
