// The Simbody engine's control cycle under callgrind: `steps` cycles (dt = 1 ms) of one built-in
// model, in free motion or with a stop held, inside runCycles() so that
// valgrind --toggle-collect=runCycles counts exactly them. bench/profile_cycle.sh runs it and
// prints instructions per step, inclusive, per stage (docs/performance.md, "profile").
//
// Usage: haptictwin-profile-cycle MODEL free|limits [STEPS]
// Free: the bench's zero-mean wrench (5 N, 0.2 N m, period 2 s) from the home configuration.
// Limits: as bench_engines, the first of its pushes that holds a stop from 3 s to 4 s, pushing on
// from the state at 3 s. Either goes back to its start state every 1000 cycles (not counted) and
// fails unless every 1000 end with no stop held (free) or with a stop held (limits).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"

namespace {

using namespace haptictwin;

constexpr double kDt = 1e-3;  // s

Vector6d freeWrench(int k) {
  const double a = std::sin(2.0 * M_PI * k / 2000.0);
  const double b = std::cos(2.0 * M_PI * k / 2000.0);
  Vector6d w;
  w << 5.0 * a, 5.0 * b, 3.0 * a, 0.2 * b, 0.2 * a, 0.2 * b;
  return w;
}

// One control cycle as the haptic loop runs it (eq. 3-4, the step, eq. 23), H = R, F = E.
void cycle(Engine& e, const Vector6d& wrench_F_H, Eigen::Isometry3d& X_HF) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  e.step(kDt, calcWrench_E_R(wrench_F_H, I, e.getX_RE(), I));
  X_HF = calcX_HF_setpoint(I, e.getX_RE(), I);
}

// bench_engines' pushes (N, N m), in its order.
std::vector<Vector6d> candidatePushes() {
  std::vector<Vector6d> c(4);
  c[0] << 40, 0, -40, 0, 3, 0;
  c[1] << 0, 0, 0, 0, 0, 10;
  c[2] << 0, 0, 0, 0, 10, 10;
  c[3] << 60, 60, 60, 5, 5, 5;
  return c;
}

int countHeld(const Engine& e) {
  int n = 0;
  for (LimitState s : e.getLimitStates()) n += s != LimitState::kFree;
  return n;
}

// The measured cycles (the callgrind toggle); noinline keeps the symbol.
__attribute__((noinline)) void runCycles(Engine& e, bool free, const Vector6d& push, int steps,
                                         Eigen::Isometry3d& X_HF) {
  for (int k = 0; k < steps; ++k) cycle(e, free ? freeWrench(k) : push, X_HF);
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
  const double t0 = engine->getTime();
  const Eigen::VectorXd q0 = engine->getQ(), qd0 = engine->getQd();
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  Vector6d push = Vector6d::Zero();
  if (!free) {
    bool found = false;
    for (const Vector6d& p : candidatePushes()) {
      engine->setState(t0, q0, qd0);
      for (int k = 0; k < 3000; ++k) cycle(*engine, p, X_HF);
      const double t = engine->getTime();
      const Eigen::VectorXd q = engine->getQ(), qd = engine->getQd();
      for (int k = 0; k < 1000; ++k) cycle(*engine, p, X_HF);
      if (countHeld(*engine) > 0) {
        engine->setState(t, q, qd);
        push = p;
        found = true;
        break;
      }
    }
    if (!found) return 1;
  }
  const double t = engine->getTime();
  const Eigen::VectorXd q = engine->getQ(), qd = engine->getQd();
  bool held_throughout = true;
  for (int done = 0; done < steps; done += 1000) {
    if (done > 0) engine->setState(t, q, qd);
    runCycles(*engine, free, push, std::min(1000, steps - done), X_HF);
    held_throughout = held_throughout && (countHeld(*engine) > 0) != free;
  }
  const int held = countHeld(*engine);
  std::printf(
      "%s %s: %d steps, stops held at the end: %d, failed steps %llu, q0 %.17g, x_HF %.17g\n",
      name.c_str(), free ? "free" : "limits", steps, held,
      static_cast<unsigned long long>(engine->getNumFailedSteps()), engine->getQ()[0],
      X_HF.translation().x());
  return held_throughout ? 0 : 1;
}
