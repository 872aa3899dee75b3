// The real-time loop's building blocks: the lock-free ring between the loop and the writer,
// the cycle-time histogram and its percentiles, and absolute-deadline scheduling.
#include <gtest/gtest.h>

#include <thread>

#include "haptictwin/node/cycle_stats.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/spsc_ring.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

TEST(SpscRing, FifoOrderFullAndEmpty) {
  SpscRing<int> ring(3);
  EXPECT_EQ(ring.getCapacity(), 4u);
  int v = -1;
  EXPECT_FALSE(ring.pop(v));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));  // full: refused, nothing overwritten
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.pop(v));
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
}

TEST(SpscRing, TwoThreadsLoseAndReorderNothing) {
  struct Rec {
    std::uint64_t k;
    double payload[8];
  };
  SpscRing<Rec> ring(256);
  constexpr std::uint64_t kN = 2'000'000;
  std::uint64_t received = 0;
  bool in_order = true;
  std::thread consumer([&] {
    Rec r;
    while (received < kN) {
      if (ring.pop(r)) {
        in_order = in_order && r.k == received && r.payload[7] == static_cast<double>(r.k);
        ++received;
      }
    }
  });
  const std::uint64_t allocations = getAllocationCount();
  for (std::uint64_t k = 0; k < kN;) {
    Rec r{k, {}};
    r.payload[7] = static_cast<double>(k);
    if (ring.push(r)) ++k;
  }
  const std::uint64_t pushed_allocations = getAllocationCount() - allocations;
  consumer.join();
  EXPECT_EQ(received, kN);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(pushed_allocations, 0u);
}

TEST(DurationHistogram, PercentilesWithinOneBin) {
  DurationHistogram h(100, 1'000'000);
  for (int i = 1; i <= 1000; ++i) h.add(i * 1000);  // 1 us .. 1 ms
  EXPECT_EQ(h.getCount(), 1000u);
  EXPECT_NEAR(h.calcPercentile_ns(0.5), 500'000, 100);
  EXPECT_NEAR(h.calcPercentile_ns(0.99), 990'000, 100);
  EXPECT_NEAR(h.calcPercentile_ns(0.999), 999'000, 100);
  EXPECT_EQ(h.getMax_ns(), 1'000'000);  // beyond the range: exact max
  EXPECT_EQ(h.getMin_ns(), 1000);
  EXPECT_NEAR(h.calcMean_ns(), 500'500, 1e-6);
  h.add(-5);  // clock oddities count as zero
  EXPECT_EQ(h.getMin_ns(), 0);
  EXPECT_THROW(DurationHistogram(0, 10), std::invalid_argument);
}

TEST(CycleStats, CountsDeadlineMissesAndJitter) {
  CycleStats s(1'000'000);
  s.add(0, 10'000, 50'000);                // on time
  s.add(1'000'000, 1'020'000, 1'100'000);  // 10 us later than the period after the first
  s.add(2'000'000, 2'005'000, 3'500'000);  // work ends after the next deadline: a miss
  EXPECT_EQ(s.getNumCycles(), 3u);
  EXPECT_EQ(s.getNumDeadlineMisses(), 1u);
  EXPECT_EQ(s.getPeriodJitter().getCount(), 2u);
  EXPECT_EQ(s.getPeriodJitter().getMax_ns(), 15'000);
  EXPECT_EQ(s.getWakeLatency().getMax_ns(), 20'000);
  EXPECT_EQ(s.getWorkTime().getMax_ns(), 1'495'000);
}

TEST(PeriodicClock, KeepsAbsoluteDeadlinesAndReanchorsWhenFarBehind) {
  PeriodicClock clock(2'000'000, 5);  // 500 Hz
  clock.start();
  const std::int64_t t0 = monotonicNow_ns();
  std::int64_t first = clock.waitNext();
  for (int k = 1; k < 50; ++k) {
    const std::int64_t deadline = clock.waitNext();
    EXPECT_EQ(deadline - first, k * 2'000'000);  // exact multiples: no drift
    EXPECT_GE(monotonicNow_ns(), deadline);
  }
  EXPECT_GE(monotonicNow_ns() - t0, 49 * 2'000'000);
  EXPECT_EQ(clock.getNumSkipped(), 0u);
  // Fall 40 ms (20 periods) behind: more than the 5 allowed, so the missed cycles are dropped.
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  const std::int64_t late = clock.waitNext();
  EXPECT_GE(clock.getNumSkipped(), 14u);
  EXPECT_EQ((late - first) % 2'000'000, 0);  // the phase is kept
  EXPECT_THROW(PeriodicClock(0), std::invalid_argument);
}

TEST(PeriodicClock, SpinningNeverReturnsBeforeTheDeadline) {
  PeriodicClock clock(1'000'000, 10, 300'000);  // 1 kHz, the last 0.3 ms spun
  clock.start();
  const std::int64_t first = clock.waitNext();
  for (int k = 1; k < 200; ++k) {
    const std::int64_t deadline = clock.waitNext();
    EXPECT_EQ(deadline - first, k * 1'000'000);
    EXPECT_GE(monotonicNow_ns(), deadline);
  }
  EXPECT_THROW(PeriodicClock(1'000'000, 10, 1'000'000), std::invalid_argument);
  EXPECT_THROW(PeriodicClock(1'000'000, 10, -1), std::invalid_argument);
}

}  // namespace
}  // namespace haptictwin
