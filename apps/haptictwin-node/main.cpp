// haptictwin-node: the twin in real time against a haptic robot (docs/node.md). SIGINT or
// SIGTERM stops it cleanly: the last cycle tells the device to hold, the recording is flushed.
#include <atomic>
#include <csignal>
#include <iostream>

#include "node_app.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) {
  g_stop.store(true);
}  // lock-free atomic: async-signal-safe

}  // namespace

int main(int argc, char** argv) {
  static_assert(std::atomic<bool>::is_always_lock_free);
  try {
    haptictwin::app::NodeOptions options;
    if (!haptictwin::app::parseNodeOptions(argc, argv, options, std::cout)) return 0;
    struct sigaction action {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return haptictwin::app::runNode(options, g_stop, std::cout).exit_code;
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-node: " << e.what() << "\n";
    return 2;
  }
}
