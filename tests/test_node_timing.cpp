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

// A busy machine may stall this thread for longer than max_catch_up periods at any moment; the
// clock then re-anchors and counts the dropped cycles. So no test assumes that no cycle was
// dropped: each checks the invariant that holds either way, that consecutive deadlines are
// (1 + cycles dropped in between) periods apart, and that waitNext() never returns early.

/// Calls waitNext() `n` times and checks every deadline against the one before it.
void expectDeadlinesOnTheGrid(PeriodicClock& clock, int n, std::int64_t& deadline) {
  const std::int64_t period = clock.getPeriod_ns();
  for (int k = 0; k < n; ++k) {
    const std::uint64_t skipped = clock.getNumSkipped();
    const std::int64_t next = clock.waitNext();
    const std::int64_t woke = monotonicNow_ns();
    const auto dropped = static_cast<std::int64_t>(clock.getNumSkipped() - skipped);
    EXPECT_EQ(next - deadline, (1 + dropped) * period)
        << "cycle " << k << ", " << dropped << " dropped";
    EXPECT_GE(woke, next) << "cycle " << k << " returned before its deadline";
    deadline = next;
  }
}

TEST(PeriodicClock, KeepsAbsoluteDeadlinesAndReanchorsWhenFarBehind) {
  constexpr std::int64_t kPeriod = 2'000'000;  // 500 Hz
  constexpr int kMaxCatchUp = 5;
  PeriodicClock clock(kPeriod, kMaxCatchUp);
  clock.start();
  std::int64_t deadline = clock.waitNext();
  expectDeadlinesOnTheGrid(clock, 49, deadline);

  // Fall 40 ms (20 periods) behind, more than the 5 allowed: the missed cycles are dropped.
  // A sleep lasts at least what was asked, so at least 20 - 1 deadlines have passed when
  // waitNext() looks, and at most one period of the new schedule has.
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  const std::uint64_t skipped = clock.getNumSkipped();
  const std::int64_t asked = monotonicNow_ns();
  const std::int64_t late = clock.waitNext();
  const auto dropped = static_cast<std::int64_t>(clock.getNumSkipped() - skipped);
  EXPECT_GE(dropped, 40'000'000 / kPeriod - 1);
  EXPECT_EQ(late - deadline, (1 + dropped) * kPeriod);  // the phase is kept
  EXPECT_GT(late, asked - kPeriod) << "re-anchored onto a deadline more than a period old";
  deadline = late;
  expectDeadlinesOnTheGrid(clock, 10, deadline);
  EXPECT_THROW(PeriodicClock(0), std::invalid_argument);
}

TEST(PeriodicClock, CatchesUpWithinMaxCatchUpWithoutDroppingCycles) {
  // Long periods, so that a busy machine's stall rarely spoils an attempt: 10 ms, 10 allowed.
  constexpr std::int64_t kPeriod = 10'000'000;
  constexpr int kMaxCatchUp = 10;
  PeriodicClock clock(kPeriod, kMaxCatchUp);
  clock.start();
  std::int64_t deadline = clock.waitNext();
  // Fall 3 periods behind, within the 10 allowed: the next deadline is the first missed one,
  // run at once, and nothing is dropped. The clock may drop cycles only if it looked more than
  // 10 periods after that deadline; it looks before it returns, so whenever it returned earlier
  // than that, dropping was wrong. A stall of more than 7 periods spoils an attempt: try again.
  int attempts = 0;
  for (bool conclusive = false; !conclusive && attempts < 20; ++attempts) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(3 * kPeriod));
    const std::uint64_t skipped = clock.getNumSkipped();
    const std::int64_t next = clock.waitNext();
    conclusive = monotonicNow_ns() - (deadline + kPeriod) <= kMaxCatchUp * kPeriod;
    if (conclusive) {
      EXPECT_EQ(clock.getNumSkipped(), skipped);
      EXPECT_EQ(next - deadline, kPeriod);
    }
    deadline = next;
    expectDeadlinesOnTheGrid(clock, 3, deadline);  // the backlog runs at once, then on time
  }
  EXPECT_LT(attempts, 20) << "every attempt was spoilt by a stall of more than 70 ms";
}

TEST(PeriodicClock, SpinningNeverReturnsBeforeTheDeadline) {
  PeriodicClock clock(1'000'000, 10, 300'000);  // 1 kHz, the last 0.3 ms spun
  clock.start();
  std::int64_t deadline = clock.waitNext();
  expectDeadlinesOnTheGrid(clock, 199, deadline);
  EXPECT_THROW(PeriodicClock(1'000'000, 10, 1'000'000), std::invalid_argument);
  EXPECT_THROW(PeriodicClock(1'000'000, 10, -1), std::invalid_argument);
}

}  // namespace
}  // namespace haptictwin
