// The Simbody engine's control cycle under callgrind: `steps` cycles (dt = 1 ms) of one built-in
// model, in free motion or with a stop held, inside runCycles() so that
// valgrind --toggle-collect=runCycles counts exactly them. bench/profile_cycle.sh runs it and
// prints instructions per step, inclusive, per stage (docs/performance.md, "profile").
//
// Usage: haptictwin-profile-cycle MODEL free|limits [STEPS]
// Free: the bench's zero-mean wrench (5 N, 0.2 N m, period 2 s) from the home configuration.
// Limits: bench_engines' push (the first that holds a stop from 3 s to 4 s), pushing on from the
// state at 3 s. Either goes back to its start state every 1000 cycles (not counted) and
// fails unless every 1000 end with no stop held (free) or with a stop held (limits).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench_scenarios.hpp"
#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"

namespace {

using namespace haptictwin;

using bench::benchCycle;
using bench::countStopsHeld;

// The measured cycles (the callgrind toggle); noinline keeps the symbol.
__attribute__((noinline)) void runCycles(Engine& e, bool free, const Vector6d& push, int steps,
                                         Eigen::Isometry3d& X_HF) {
  for (int k = 0; k < steps; ++k) X_HF = benchCycle(e, free ? bench::freeWrench_F_H(k) : push);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MODEL free|limits [STEPS]\n", argv[0]);
    return 2;
  }
  const std::string name = argv[1];
  const bool free = std::string(argv[2]) == "free";
  const int steps = argc > 3 ? std::atoi(argv[3]) : 2000;
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(name));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  engine->setState(0.0, getHomeConfiguration(getBuiltinModel(name), *model),
                   Eigen::VectorXd::Zero(model->getNumJoints()));
  const Eigen::VectorXd q0 = engine->getQ();
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  Vector6d push = Vector6d::Zero();
  if (!free) {
    // From the state at 3 s of bench_engines' holding push (bench_scenarios.hpp).
    push = bench::findHoldingPush(model, q0);
    for (int k = 0; k < bench::kPushSettleSteps; ++k) X_HF = benchCycle(*engine, push);
  }
  const double t = engine->getTime();
  const Eigen::VectorXd q = engine->getQ(), qd = engine->getQd();
  bool held_throughout = true;
  for (int done = 0; done < steps; done += 1000) {
    if (done > 0) engine->setState(t, q, qd);
    runCycles(*engine, free, push, std::min(1000, steps - done), X_HF);
    held_throughout = held_throughout && (countStopsHeld(*engine) > 0) != free;
  }
  const int held = countStopsHeld(*engine);
  std::printf(
      "%s %s: %d steps, stops held at the end: %d, failed steps %llu, q0 %.17g, x_HF %.17g\n",
      name.c_str(), free ? "free" : "limits", steps, held,
      static_cast<unsigned long long>(engine->getNumFailedSteps()), engine->getQ()[0],
      X_HF.translation().x());
  return held_throughout ? 0 : 1;
}
