// The benchmarks' two scenarios, defined once for bench_engines and haptictwin-profile-cycle
// (docs/performance.md): a zero-mean wrench for free motion and the push that holds a stop.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/robot_model.hpp"

namespace haptictwin::bench {

constexpr double kBenchDt = 1e-3;       // s, the control period of every scenario
constexpr int kFreePeriodSteps = 2000;  // steps (2 s) per period of the free wrench

/// Free motion at step k: a zero-mean wrench at F in H (5 N, 3 N, 0.2 N m, period 2 s) that
/// moves every built-in model around its home configuration without reaching a limit.
inline Vector6d freeWrench_F_H(int k) {
  const double phase = 2.0 * M_PI * static_cast<double>(k % kFreePeriodSteps) / kFreePeriodSteps;
  const double a = std::sin(phase), b = std::cos(phase);
  Vector6d w;
  w << 5.0 * a, 5.0 * b, 3.0 * a, 0.2 * b, 0.2 * a, 0.2 * b;
  return w;
}

/// Constant pushes at F in H (N, N m), tried in this order by findHoldingPush.
inline std::vector<Vector6d> candidatePushes() {
  std::vector<Vector6d> c(4);
  c[0] << 40, 0, -40, 0, 3, 0;
  c[1] << 0, 0, 0, 0, 0, 10;  // the UR16e's wrist 3 onto its stop at 2 pi
  c[2] << 0, 0, 0, 0, 10, 10;
  c[3] << 60, 60, 60, 5, 5, 5;
  return c;
}

/// Joints held at a stop (lower or upper) after the last step.
inline int countStopsHeld(const Engine& e) {
  int n = 0;
  for (LimitState s : e.getLimitStates()) n += s != LimitState::kFree;
  return n;
}

/// One control cycle with H = R and F = E (eq. 3-4, the step, eq. 23); returns X_HF*.
inline Eigen::Isometry3d benchCycle(Engine& e, const Vector6d& wrench_F_H) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  e.step(kBenchDt, calcWrench_E_R(wrench_F_H, I, e.getX_RE(), I));
  return calcX_HF_setpoint(I, e.getX_RE(), I);
}

/// Steps of a push before the hold is checked (3 s), and the steps it must hold (1 s).
constexpr int kPushSettleSteps = 3000;
constexpr int kPushHoldSteps = 1000;

/// The first candidate push that, on the Simbody engine from `home` at rest, holds at least one
/// stop in every cycle from 3 s to 4 s; the last candidate if none does.
inline Vector6d findHoldingPush(const std::shared_ptr<const RobotModel>& model,
                                const Eigen::VectorXd& home) {
  const std::vector<Vector6d> pushes = candidatePushes();
  for (const Vector6d& p : pushes) {
    auto e = makeSimbodyEngine(model, TwinParameters{});
    e->setState(0.0, home, Eigen::VectorXd::Zero(model->getNumJoints()));
    for (int k = 0; k < kPushSettleSteps; ++k) benchCycle(*e, p);
    bool held = true;
    for (int k = 0; k < kPushHoldSteps && held; ++k) {
      benchCycle(*e, p);
      held = countStopsHeld(*e) > 0;
    }
    if (held) return p;
  }
  return pushes.back();
}

}  // namespace haptictwin::bench
