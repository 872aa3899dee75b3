// haptictwin-excavator: the operator drives the 1:10 excavator's shovel into its joint limits on
// purpose, several at once, the boom reaching its lower limit while the stick moves (paper
// Fig. 5). Scenario: apps/excavator/excavator.ini (built in; --config and options override).
#include "closed_loop_app.hpp"

extern const char kExcavatorScenario[];
extern const char kExcavatorScenarioSource[];  // "apps/excavator/excavator.ini"

int main(int argc, char** argv) {
  return haptictwin::app::runClosedLoopApp(
      argc, argv, "haptictwin-excavator",
      "Closed loop on the excavator twin: joint limits, several at once, and the impulse at the "
      "boom's limit (paper Fig. 5).",
      kExcavatorScenario, kExcavatorScenarioSource);
}
