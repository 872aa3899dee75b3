// haptictwin-node: the twin in real time against a haptic robot (docs/node.md). SIGINT or
// SIGTERM stops it cleanly: the last cycle tells the device to hold, the recording is flushed.
#include <iostream>

#include "command_line.hpp"
#include "node_app.hpp"
#include "stop_signals.hpp"

int main(int argc, char** argv) {
  try {
    haptictwin::app::NodeOptions options;
    if (!haptictwin::app::parseNodeOptions(argc, argv, options, std::cout)) return 0;
    const std::atomic<bool>& stop = haptictwin::app::installStopSignals();
    return haptictwin::app::runNode(options, stop, std::cout).exit_code;
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-node: " << haptictwin::app::describeFailure(e) << "\n";
    return 2;
  }
}
