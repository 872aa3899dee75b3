// haptictwin-step-profile: a fixed run of Simbody engine steps to count with callgrind
// (docs/performance.md, "Profile"): instructions per step are exact and load-independent, where
// bench_engines' wall-clock ratios are not.
//
//   valgrind --tool=callgrind --toggle-collect='*EngineBase::step*'
//     build/bin/haptictwin-step-profile panda limits 8000
//
// (EngineBase::step: the engine's step with its finite-state guard, the one call per cycle that
// no link-time optimisation can inline into this program.)//
// prints the steps taken and the final state; callgrind's collected instructions / steps =
// instructions per step. Scenarios as in bench_engines: "free" is its zero-mean wrench at the
// flange (5 N, 0.2 N m, period 2 s), "limits" the constant push (40, 0, -40, 0, 3, 0) that holds a
// Panda stop (the first steps before the stop engages are counted too).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"

int main(int argc, char** argv) {
  using namespace haptictwin;
  const char* name = argc > 1 ? argv[1] : "panda";
  const bool limits = argc > 2 && std::strcmp(argv[2], "limits") == 0;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 8000;
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(name));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  engine->setState(0.0, getHomeConfiguration(getBuiltinModel(name), *model),
                   Eigen::VectorXd::Zero(model->getNumJoints()));
  Vector6d wrench;
  wrench << 40, 0, -40, 0, 3, 0;
  int held = 0;
  for (int k = 0; k < steps; ++k) {
    if (!limits) {
      const double a = std::sin(2.0 * M_PI * k / 2000.0);
      const double b = std::cos(2.0 * M_PI * k / 2000.0);
      wrench << 5.0 * a, 5.0 * b, 3.0 * a, 0.2 * b, 0.2 * a, 0.2 * b;
    }
    engine->step(1e-3, wrench);
    for (LimitState s : engine->getLimitStates()) {
      if (s != LimitState::kFree) {
        ++held;
        break;
      }
    }
  }
  std::printf("%s %s: %d steps, %d with a stop held\n", name, limits ? "limits" : "free", steps,
              held);
  // The final state to the last digit: a build change that keeps the arithmetic keeps these.
  for (int i = 0; i < engine->getQ().size(); ++i) {
    std::printf("q[%d] = %.17g qd[%d] = %.17g\n", i, engine->getQ()[i], i, engine->getQd()[i]);
  }
  return 0;
}
