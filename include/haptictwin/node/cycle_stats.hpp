// Timing statistics of a periodic loop, gathered without allocating: a fixed-bin histogram per
// quantity, from which the node reports p50, p99, p99.9 and max at exit.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "haptictwin/io/json.hpp"

namespace haptictwin {

/// Histogram of durations with fixed bins of `bin_ns` nanoseconds up to `range_ns`; longer
/// samples land in an overflow count and still update the maximum exactly.
class DurationHistogram {
 public:
  DurationHistogram(std::int64_t bin_ns = 100, std::int64_t range_ns = 20'000'000);

  /// Adds one sample (ns; negative values count as 0). Never allocates or throws.
  void add(std::int64_t ns) noexcept;

  std::uint64_t getCount() const { return count_; }
  /// The smallest duration (ns) that at least fraction p (0..1] of the samples do not exceed,
  /// to within one bin (the bin's upper edge; the exact max for samples beyond the range).
  std::int64_t calcPercentile_ns(double p) const;
  std::int64_t getMax_ns() const { return max_ns_; }
  std::int64_t getMin_ns() const { return count_ ? min_ns_ : 0; }
  double calcMean_ns() const { return count_ ? sum_ns_ / static_cast<double>(count_) : 0.0; }
  std::int64_t getBin_ns() const { return bin_ns_; }
  void reset() noexcept;

 private:
  std::int64_t bin_ns_, range_ns_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t overflow_ = 0, count_ = 0;
  std::int64_t max_ns_ = 0, min_ns_ = 0;
  double sum_ns_ = 0.0;
};

/// What a periodic loop measures each cycle.
class CycleStats {
 public:
  explicit CycleStats(std::int64_t period_ns);

  /// One cycle: the deadline it was scheduled for, when it woke, and when its work ended (all
  /// CLOCK_MONOTONIC ns). A cycle whose work ends after the next deadline is a deadline miss.
  void add(std::int64_t deadline_ns, std::int64_t wake_ns, std::int64_t end_ns) noexcept;
  /// Counts a re-anchoring of the schedule after the loop fell too far behind.
  void addSkippedCycles(std::uint64_t n) noexcept { skipped_ += n; }

  std::int64_t getPeriod_ns() const { return period_ns_; }
  std::uint64_t getNumCycles() const { return wake_latency_.getCount(); }
  std::uint64_t getNumDeadlineMisses() const { return misses_; }
  std::uint64_t getNumSkippedCycles() const { return skipped_; }
  /// Wake-up latency: wake - deadline (ns).
  const DurationHistogram& getWakeLatency() const { return wake_latency_; }
  /// Work per cycle: end - wake (ns).
  const DurationHistogram& getWorkTime() const { return work_; }
  /// |interval between consecutive wake-ups - period| (ns): the jitter the haptic robot sees.
  const DurationHistogram& getPeriodJitter() const { return jitter_; }

  /// "wake latency p50 3.1 us, p99 ..., p99.9 ..., max ...; work ...; jitter ...; misses N".
  void printText(std::ostream& out) const;
  /// The same as a JSON object (durations in us, rate in Hz). Not real-time: allocates.
  Json toJson() const;

 private:
  std::int64_t period_ns_;
  DurationHistogram wake_latency_, work_, jitter_;
  std::int64_t last_wake_ns_ = -1;
  std::uint64_t misses_ = 0, skipped_ = 0;
};

}  // namespace haptictwin
