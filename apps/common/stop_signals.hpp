// The one way the long-running apps (haptictwin-node, haptictwin-device-sim) stop on SIGINT or
// SIGTERM: a handler that sets a flag, which their loops read once per period.
#pragma once

#include <atomic>

namespace haptictwin::app {

/// Installs the SIGINT and SIGTERM handler (sigaction) and returns the flag it sets; every call
/// returns the same flag. The handler only stores to a lock-free atomic (async-signal-safe).
/// SA_RESTART is set: the stop is the flag, read within a period by the loops (whose own waits,
/// clock_nanosleep and ppoll, are retried after EINTR anyway), so no other call in the process
/// (a write of the recording, stdio, the view server) fails with EINTR because a stop was asked.
/// Throws std::runtime_error when sigaction refuses.
const std::atomic<bool>& installStopSignals();

}  // namespace haptictwin::app
