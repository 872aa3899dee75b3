#include "haptictwin/node/periodic_clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace haptictwin {

std::int64_t monotonicNow_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

RealtimeStatus enableRealtime(int priority, bool lock_memory) {
  RealtimeStatus status;
  // Linux delays timer wake-ups of normal threads by up to 50 us to batch them; 1 ns asks for
  // none (it is always allowed).
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  sched_param sp{};
  sp.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (err == 0) {
    status.fifo = true;
  } else {
    status.warnings += "SCHED_FIFO priority " + std::to_string(priority) + " refused (" +
                       std::strerror(err) +
                       "): the loop runs with normal scheduling and more jitter. Permit it with "
                       "an rtprio limit (/etc/security/limits.d: '@realtime - rtprio 99'), "
                       "'setcap cap_sys_nice+ep' on the binary, or run as root.\n";
  }
  if (lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      status.locked = true;
    } else {
      status.warnings += std::string("mlockall refused (") + std::strerror(errno) +
                         "): page faults may add latency. Permit it with a memlock limit "
                         "('@realtime - memlock unlimited') or cap_ipc_lock.\n";
    }
  }
  return status;
}

PeriodicClock::PeriodicClock(std::int64_t period_ns, int max_catch_up, std::int64_t spin_ns)
    : period_ns_(period_ns), max_catch_up_(max_catch_up), spin_ns_(spin_ns) {
  if (period_ns <= 0 || max_catch_up < 0 || spin_ns < 0 || spin_ns >= period_ns) {
    throw std::invalid_argument(
        "PeriodicClock: need period > 0 ns, max_catch_up >= 0 and 0 <= spin < period, got " +
        std::to_string(period_ns) + " ns, " + std::to_string(max_catch_up) + ", " +
        std::to_string(spin_ns) + " ns");
  }
}

void PeriodicClock::start() noexcept {
  next_ns_ = monotonicNow_ns() + period_ns_;
  skipped_ = 0;
}

std::int64_t PeriodicClock::waitNext() noexcept {
  const std::int64_t now = monotonicNow_ns();
  if (now - next_ns_ > static_cast<std::int64_t>(max_catch_up_) * period_ns_) {
    // Too far behind to catch up sensibly: drop the missed cycles, keep the phase.
    const std::int64_t behind = (now - next_ns_) / period_ns_;
    skipped_ += static_cast<std::uint64_t>(behind);
    next_ns_ += behind * period_ns_;
  }
  const std::int64_t wake_ns = next_ns_ - spin_ns_;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wake_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(wake_ns % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  while (spin_ns_ > 0 && monotonicNow_ns() < next_ns_) {
  }
  const std::int64_t deadline = next_ns_;
  next_ns_ += period_ns_;
  return deadline;
}

}  // namespace haptictwin
