// haptictwin-panda: random hand motion on the Panda twin at several force limits, measuring the
// haptic robot's tracking error (paper Fig. 7). Scenario: apps/panda/panda.ini.
#include "closed_loop_app.hpp"

extern const char kPandaScenario[];
extern const char kPandaScenarioSource[];  // "apps/panda/panda.ini"

int main(int argc, char** argv) {
  return haptictwin::app::runClosedLoopApp(
      argc, argv, "haptictwin-panda",
      "Closed loop on the Panda twin: random motion at F_max = 10, 20, 40 N and unlimited; the "
      "tracking error between the haptic robot's setpoint and its pose (paper Fig. 7).",
      kPandaScenario, kPandaScenarioSource);
}
