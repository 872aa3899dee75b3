// Absolute-deadline scheduling for a fixed-rate loop (clock_nanosleep with TIMER_ABSTIME on
// CLOCK_MONOTONIC): deadlines are start + k * period, so sleep and work time never accumulate
// into drift, and real-time scheduling (SCHED_FIFO, mlockall) when the system permits it.
#pragma once

#include <cstdint>
#include <string>

namespace haptictwin {

/// CLOCK_MONOTONIC now (ns).
std::int64_t monotonicNow_ns() noexcept;

/// What enableRealtime() obtained; `warnings` says what was refused and how to permit it.
struct RealtimeStatus {
  bool fifo = false;    ///< SCHED_FIFO on the calling thread
  bool locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::string warnings;
};

/// Asks for SCHED_FIFO at `priority` (1..99) for the calling thread and, with `lock_memory`,
/// locks all pages. Never throws: refusals are reported in the result.
RealtimeStatus enableRealtime(int priority, bool lock_memory);

class PeriodicClock {
 public:
  /// period_ns > 0; when the loop is more than `max_catch_up` periods late, the schedule is
  /// re-anchored (same phase, the missed deadlines dropped) instead of running the missed cycles back to back. The last `spin_ns`
  /// (ns, in [0, period)) before each deadline are busy-waited instead of slept: waking an idle
  /// CPU (or a virtual CPU) from a timer can take hundreds of microseconds, spinning does not.
  explicit PeriodicClock(std::int64_t period_ns, int max_catch_up = 10, std::int64_t spin_ns = 0);

  /// Anchors the first deadline at now + one period.
  void start() noexcept;
  /// Sleeps until the current deadline (returns at once when it has passed), then advances it.
  /// Returns the deadline just waited for (ns).
  std::int64_t waitNext() noexcept;

  std::int64_t getPeriod_ns() const { return period_ns_; }
  /// Cycles dropped by re-anchoring since start().
  std::uint64_t getNumSkipped() const { return skipped_; }

 private:
  std::int64_t period_ns_;
  int max_catch_up_;
  std::int64_t spin_ns_;
  std::int64_t next_ns_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace haptictwin
