// haptictwin-scara: the SCARA is stretched through its singularity q2 = 0 and folded back,
// several times (paper Fig. 6). Scenario: apps/scara/scara.ini.
#include "closed_loop_app.hpp"

extern const char kScaraScenario[];
extern const char kScaraScenarioSource[];  // "apps/scara/scara.ini"

int main(int argc, char** argv) {
  return haptictwin::app::runClosedLoopApp(
      argc, argv, "haptictwin-scara",
      "Closed loop on the SCARA twin: through the stretched-arm singularity and back (paper "
      "Fig. 6).",
      kScaraScenario, kScaraScenarioSource);
}
