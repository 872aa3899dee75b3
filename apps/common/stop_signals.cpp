#include "stop_signals.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>

namespace haptictwin::app {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);  // async-signal-safe to store

void onStopSignal(int) {
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& installStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGINT, SIGTERM}) {
    if (sigaction(signal, &action, nullptr) != 0) {
      throw std::runtime_error(std::string("sigaction(") +
                               (signal == SIGINT ? "SIGINT" : "SIGTERM") +
                               "): " + std::strerror(errno));
    }
  }
  return g_stop;
}

}  // namespace haptictwin::app
