// The wrench-log replay of haptictwin-batch: the sample at t in the step starting at t, zero
// before the first sample, held or interpolated between samples, held after the last.
#include <gtest/gtest.h>

#include <vector>

#include "haptictwin/io/wrench_log_replay.hpp"
#include "haptictwin/util/allocation_counter.hpp"

using namespace haptictwin;
using Interpolation = WrenchLogInterpolation;

namespace {

TimedRow sample(double t, double fx, double mz) {
  TimedRow row;
  row.time_s = t;
  row.values = {fx, 0.0, 0.0, 0.0, 0.0, mz};
  return row;
}

const std::vector<TimedRow> kLog = {sample(0.002, 1.0, -1.0), sample(0.004, 3.0, -5.0)};

}  // namespace

TEST(WrenchLogReplay, HoldAppliesEachSampleFromItsTimeOn) {
  WrenchLogReplay replay(kLog, Interpolation::kHold);
  EXPECT_EQ(replay.at(0.0), Vector6d::Zero());  // before the first sample: no wrench
  EXPECT_EQ(replay.at(0.001), Vector6d::Zero());
  EXPECT_EQ(replay.at(0.002)[0], 1.0);   // the sample at t, in the step starting at t
  EXPECT_EQ(replay.at(0.002)[5], -1.0);  // asked again at the same t: the same
  EXPECT_EQ(replay.at(0.003)[0], 1.0);   // held
  EXPECT_EQ(replay.at(0.004)[0], 3.0);
  EXPECT_EQ(replay.at(0.1)[5], -5.0);  // after the last: the last, held
}

TEST(WrenchLogReplay, LinearInterpolatesTowardsTheNextSample) {
  WrenchLogReplay replay(kLog, Interpolation::kLinear);
  EXPECT_EQ(replay.at(0.001), Vector6d::Zero());
  EXPECT_EQ(replay.at(0.002)[0], 1.0);
  const Vector6d mid = replay.at(0.003);
  EXPECT_DOUBLE_EQ(mid[0], 2.0);
  EXPECT_DOUBLE_EQ(mid[5], -3.0);
  EXPECT_EQ(mid[1], 0.0);
  EXPECT_EQ(replay.at(0.004)[0], 3.0);
  EXPECT_EQ(replay.at(0.005)[0], 3.0);  // no next sample: held, not extrapolated
}

TEST(WrenchLogReplay, AnEmptyLogIsNoWrench) {
  const std::vector<TimedRow> none;
  WrenchLogReplay replay(none, Interpolation::kLinear);
  EXPECT_EQ(replay.at(1.0), Vector6d::Zero());
}

TEST(WrenchLogReplay, AStepsWrenchAllocatesNothing) {
  WrenchLogReplay replay(kLog, Interpolation::kLinear);
  Vector6d sum = Vector6d::Zero();
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 10; ++k) sum += replay.at(k * 1e-3);
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_DOUBLE_EQ(sum[0], 1.0 + 2.0 + 3.0 * 6);  // 0.002, 0.003 (interpolated), 0.004..0.009
}
