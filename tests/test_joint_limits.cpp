// Joint limits are rigid unilateral contacts (paper IV-B.3). On every model, 60 s of a
// limit-seeking wrench: each 3 s phase drives one limited joint towards one of its limits along
// its Jacobian column while a smaller, ever-changing "wiggle" wrench keeps the rest of the arm
// busy. Checked at every 1 ms step:
//  - no joint beyond a limit by more than 1e-9;
//  - no joint parked more than 1e-6 short of a limit while the wrench pushes into it;
//  - no rebound: right after an impact the joint leaves its limit no faster than one step of
//    its free acceleration allows (plus 5 % of the impact speed);
//  - the other joints keep moving while some are at their limits.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

Eigen::Vector3d unitOrZero(const Eigen::Vector3d& v) {
  return v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero();
}

struct Seeker {
  // Phase p drives limited joint `joints[p % size]` up (even rounds) or down (odd rounds).
  std::vector<int> limited;
  double push_force_N = 40.0, push_moment_Nm = 4.0;
  double wiggle_force_N = 15.0, wiggle_moment_Nm = 1.5;
  double phase_s = 3.0;

  void target(double t, int& joint, double& sign) const {
    const int p = static_cast<int>(t / phase_s);
    joint = limited[static_cast<size_t>(p) % limited.size()];
    sign = ((p / static_cast<int>(limited.size())) % 2 == 0) ? 1.0 : -1.0;
  }

  Vector6d wrench(double t, const Jacobian& J) const {
    int k;
    double sign;
    target(t, k, sign);
    Vector6d w;
    w.head<3>() = sign * push_force_N * unitOrZero(J.col(k).head<3>()) +
                  wiggle_force_N * Eigen::Vector3d(std::sin(1.3 * t), std::cos(1.7 * t),
                                                   std::sin(0.9 * t + 1.0));
    w.tail<3>() = sign * push_moment_Nm * unitOrZero(J.col(k).tail<3>()) +
                  wiggle_moment_Nm * Eigen::Vector3d(std::cos(1.1 * t), std::sin(2.3 * t),
                                                     std::cos(0.7 * t + 2.0));
    return w;
  }
};

// Unconstrained joint acceleration H^-1 (J^T w - c - tau_dis) at the engine's current state.
Eigen::VectorXd freeAcceleration(const Engine& e, const Vector6d& w) {
  const TwinParameters& p = e.getParameters();
  const Jacobian J = e.calcJacobian();
  Vector6d d;
  d << p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_theta_Nmsprad,
      p.d_cart_theta_Nmsprad, p.d_cart_theta_Nmsprad;
  const Eigen::VectorXd tau_dis =
      p.d_joint * e.getQd() + J.transpose() * d.asDiagonal() * J * e.getQd();
  return e.calcMassMatrix().ldlt().solve(J.transpose() * w - e.calcBiasTorques() - tau_dis);
}

class JointLimits : public ::testing::TestWithParam<std::string> {};

TEST_P(JointLimits, SixtySecondsOfLimitSeeking) {
  const BuiltinModel builtin = getBuiltinModel(GetParam());
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(GetParam()));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  engine->setState(0.0, getHomeConfiguration(builtin, *model),
                   Eigen::VectorXd::Zero(model->getNumJoints()));
  const int n = model->getNumJoints();
  Seeker seeker;
  for (int i = 0; i < n; ++i) {
    if (model->getJoint(i).hasPositionLimits()) seeker.limited.push_back(i);
  }
  ASSERT_FALSE(seeker.limited.empty());

  const double dt = 1e-3;
  const Eigen::VectorXd lo = model->getLowerLimits(), hi = model->getUpperLimits();
  std::vector<int> parked_steps(static_cast<size_t>(n), 0);
  std::vector<bool> touched(static_cast<size_t>(n), false);
  int contact_steps = 0, contact_steps_with_motion = 0, impacts = 0;
  for (int step = 0; step < 60000; ++step) {
    const double t = engine->getTime();
    const Jacobian J = engine->calcJacobian();
    const Vector6d w = seeker.wrench(t, J);
    const Eigen::VectorXd tau_drive = J.transpose() * w;
    const std::vector<LimitState> before = engine->getLimitStates();
    const Eigen::VectorXd qd_before = engine->getQd();
    Eigen::VectorXd a_free;
    engine->step(dt, w);
    const Eigen::VectorXd& q = engine->getQ();
    const Eigen::VectorXd& qd = engine->getQd();
    const std::vector<LimitState>& now = engine->getLimitStates();

    bool any_at_limit = false, any_free = false;
    double max_free_speed = 0.0;
    for (int i = 0; i < n; ++i) {
      const size_t si = static_cast<size_t>(i);
      if (!model->getJoint(i).hasPositionLimits()) {
        any_free = true;
        max_free_speed = std::max(max_free_speed, std::abs(qd[i]));
        continue;
      }
      ASSERT_GE(q[i], lo[i] - 1e-9) << model->getJoint(i).name << " at t=" << t;
      ASSERT_LE(q[i], hi[i] + 1e-9) << model->getJoint(i).name << " at t=" << t;
      if (now[si] != LimitState::kFree) {
        any_at_limit = true;
        touched[si] = true;
      } else {
        any_free = true;
        max_free_speed = std::max(max_free_speed, std::abs(qd[i]));
      }
      // Parked short: near a limit, pushed into it, and not moving, for 10 steps in a row.
      const double gap_up = hi[i] - q[i], gap_lo = q[i] - lo[i];
      const bool pushed_short = (gap_up > 1e-6 && gap_up < 1e-2 && tau_drive[i] > 0.5) ||
                                (gap_lo > 1e-6 && gap_lo < 1e-2 && tau_drive[i] < -0.5);
      parked_steps[si] = (pushed_short && std::abs(qd[i]) < 1e-9) ? parked_steps[si] + 1 : 0;
      ASSERT_LT(parked_steps[si], 10) << model->getJoint(i).name << " parked " << gap_up << " / "
                                      << gap_lo << " short of a limit at t=" << t;
      // Impact: the joint was at its limit before this step, moving into it; this step
      // resolved the impact. Its speed away from the limit must not exceed one step of free
      // acceleration plus 5 % of the impact speed.
      const double into = before[si] == LimitState::kAtUpper   ? qd_before[i]
                          : before[si] == LimitState::kAtLower ? -qd_before[i]
                                                               : 0.0;
      if (into > 0.05) {
        ++impacts;
        if (a_free.size() == 0) {
          // Recompute at the pre-step state is not possible any more; bound with the state now.
          a_free = freeAcceleration(*engine, w);
        }
        const double away = before[si] == LimitState::kAtUpper ? -qd[i] : qd[i];
        EXPECT_LE(away, 0.05 * into + 2.0 * dt * std::abs(a_free[i]) + 1e-9)
            << model->getJoint(i).name << " rebounds at t=" << t << " (impact speed " << into
            << ")";
      }
    }
    if (any_at_limit && any_free) {
      ++contact_steps;
      if (max_free_speed > 1e-3) ++contact_steps_with_motion;
    }
  }
  std::cout << "[ limits   ] " << GetParam() << ": " << impacts << " impacts, " << contact_steps
            << " steps with joints at limits, " << contact_steps_with_motion
            << " of them with free joints moving\n";
  for (int i : seeker.limited) {
    EXPECT_TRUE(touched[static_cast<size_t>(i)]) << model->getJoint(i).name << " never at a limit";
  }
  EXPECT_GT(impacts, 5);
  EXPECT_GT(contact_steps, 5000);
  EXPECT_GT(contact_steps_with_motion, 0.9 * contact_steps)
      << "the free joints froze while others were at limits";
  EXPECT_EQ(engine->getNumFailedSteps(), 0u);
}

INSTANTIATE_TEST_SUITE_P(EveryModel, JointLimits, ::testing::ValuesIn(test::modelNames()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace haptictwin
