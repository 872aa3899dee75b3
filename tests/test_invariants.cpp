// Internal invariants (haptictwin/util/invariant.hpp): a violated check prints file:line, the
// condition and its message and aborts when checks are compiled in (builds without NDEBUG, or
// -DHAPTICTWIN_CHECK_INVARIANTS=ON as in tools/sanitize-and-fuzz.sh), and costs nothing
// otherwise. Engine::step's "caller guarantees" are such checks: the Twin refuses bad input
// before the engine (test_step_guard, test_setpoint_safety); an engine called directly against
// its contract aborts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/invariant.hpp"

namespace haptictwin {
namespace {

#define SKIP_UNLESS_INVARIANT_CHECKS()                                                 \
  if (!kInvariantChecksEnabled) {                                                      \
    GTEST_SKIP() << "invariant checks are compiled out of this build (NDEBUG without " \
                    "HAPTICTWIN_CHECK_INVARIANTS); configure with "                    \
                    "-DHAPTICTWIN_CHECK_INVARIANTS=ON to run this test";               \
  }

std::shared_ptr<const RobotModel> panda() {
  static auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  return model;
}

std::unique_ptr<Engine> makeEngine(const std::string& name) {
  return name == "simbody" ? makeSimbodyEngine(panda(), TwinParameters{})
                           : makeReferenceEngine(panda(), TwinParameters{});
}

TEST(Invariant, AFailedCheckAbortsNamingFileLineConditionAndMessage) {
  SKIP_UNLESS_INVARIANT_CHECKS();
  const int two = 2;
  EXPECT_DEATH(HAPTICTWIN_INVARIANT(two + two == 5, "arithmetic holds"),
               "test_invariants\\.cpp:[0-9]+: invariant failed: two \\+ two == 5: "
               "arithmetic holds");
  HAPTICTWIN_INVARIANT(two + two == 4, "arithmetic holds");  // a check that holds is silent
}

// Compiled out, the condition is not even evaluated: zero cost in Release.
TEST(Invariant, TheConditionIsEvaluatedOnlyWhenChecksAreCompiledIn) {
  int evaluations = 0;
  HAPTICTWIN_INVARIANT(++evaluations > 0, "counts its evaluations");
  EXPECT_EQ(evaluations, kInvariantChecksEnabled ? 1 : 0);
}

class EngineContract : public ::testing::TestWithParam<std::string> {};

TEST_P(EngineContract, ANonPositiveOrNonFiniteTimeStepAborts) {
  SKIP_UNLESS_INVARIANT_CHECKS();
  for (double dt : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::infinity()}) {
    EXPECT_DEATH(makeEngine(GetParam())->step(dt, Vector6d::Zero()),
                 "invariant failed: .*dt_s must be positive and finite")
        << "dt " << dt;
  }
}

TEST_P(EngineContract, ANonFiniteWrenchAborts) {
  SKIP_UNLESS_INVARIANT_CHECKS();
  Vector6d w = Vector6d::Zero();
  w[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DEATH(makeEngine(GetParam())->step(1e-3, w),
               "invariant failed: wrench_E_R.allFinite\\(\\): .*must be finite");
}

// Without the checks the contract is still not needed for safety: the step guard fails the step
// and holds the state.
TEST_P(EngineContract, WithoutTheChecksANonFiniteWrenchIsAFailedStep) {
  if (kInvariantChecksEnabled) GTEST_SKIP() << "invariant checks are compiled in: it aborts";
  const auto engine = makeEngine(GetParam());
  const Eigen::VectorXd q = engine->getQ();
  engine->step(1e-3, Vector6d::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(engine->getNumFailedSteps(), 1u);
  EXPECT_EQ((engine->getQ() - q).norm(), 0.0);
  EXPECT_EQ(engine->getTime(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(BothEngines, EngineContract, ::testing::Values("simbody", "reference"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace haptictwin
