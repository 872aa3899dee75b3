// The Simbody engine's control cycle under callgrind: `steps` cycles (dt = 1 ms) of one built-in
// model, in free motion or with a stop held, inside runCycles() so that
// valgrind --toggle-collect=runCycles counts exactly them. bench/profile_cycle.sh runs it and
// prints instructions per step, inclusive, per stage (docs/performance.md, "profile").
//
// Usage: haptictwin-profile-cycle MODEL free|limits [STEPS]
// Free: the bench's zero-mean wrench (5 N, 0.2 N m, period 2 s). Limits: after 3 s of the push
// (40, 0, -40, 0, 3, 0) N, N m (the UR16e: 10 N m about z, its wrist onto 2 pi), every measured
// cycle keeps pushing; the program fails if no stop is held at the end.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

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
  Vector6d push;
  if (name == "ur16e") {
    push << 0, 0, 0, 0, 0, 10;
  } else {
    push << 40, 0, -40, 0, 3, 0;
  }
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  if (!free) {
    for (int k = 0; k < 3000; ++k) cycle(*engine, push, X_HF);
  }
  runCycles(*engine, free, push, steps, X_HF);
  int held = 0;
  for (LimitState s : engine->getLimitStates()) held += s != LimitState::kFree;
  std::printf("%s %s: %d steps, stops held at the end: %d, q0 %.17g, x_HF %.17g\n", name.c_str(),
              free ? "free" : "limits", steps, held, engine->getQ()[0], X_HF.translation().x());
  return (free ? held == 0 : held > 0) ? 0 : 1;
}
