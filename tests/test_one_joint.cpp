// One-joint twins against the closed-form solution of J qdd + b qd = tau (constant tau, at rest
// at t = 0): qd = tau/b (1 - exp(-b t / J)), q = tau/b (t - J/b (1 - exp(-b t / J))).
// Simbody's semi-explicit Euler step is first order, so the error must shrink ~10x per 10x dt.
#include <gtest/gtest.h>

#include <cmath>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"

namespace haptictwin {
namespace {

struct Case {
  JointType type;
  double inertia;  // J: kg m^2 or kg
  double damping;  // b: N m s or N s/m
  Vector6d wrench_E_R;
  double tau;  // generalized force (N m or N)
};

std::shared_ptr<const RobotModel> oneJointModel(JointType type, double r) {
  Joint j;
  j.name = "j";
  j.type = type;
  j.axis = Eigen::Vector3d::UnitZ();
  j.lower = -1e3;
  j.upper = 1e3;
  Eigen::Isometry3d X_CE = Eigen::Isometry3d::Identity();
  X_CE.translation() << r, 0, 0;
  return std::make_shared<const RobotModel>("one", "test", "base", "tip", 1.0,
                                            std::vector<Joint>{j}, X_CE);
}

// max |q - q_exact| over 3 s at step dt.
double maxError(const std::shared_ptr<const RobotModel>& model, const Case& c, double dt) {
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  const double T = c.inertia / c.damping;
  double err = 0.0;
  const int steps = static_cast<int>(std::lround(3.0 / dt));
  for (int k = 1; k <= steps; ++k) {
    engine->step(dt, c.wrench_E_R);
    const double t = k * dt;
    const double q = c.tau / c.damping * (t - T * (1.0 - std::exp(-t / T)));
    err = std::max(err, std::abs(engine->getQ()[0] - q));
  }
  const double t = steps * dt;
  const double qd = c.tau / c.damping * (1.0 - std::exp(-t / T));
  EXPECT_NEAR(engine->getQd()[0], qd, 20 * dt * std::abs(qd));
  return err;
}

void checkConvergence(const std::shared_ptr<const RobotModel>& model, const Case& c) {
  const double e3 = maxError(model, c, 1e-3);
  const double e4 = maxError(model, c, 1e-4);
  const double q_final = c.tau / c.damping * 3.0;
  EXPECT_LT(e3, 1e-2 * std::abs(q_final));
  EXPECT_LT(e4, 1e-3 * std::abs(q_final));
  EXPECT_GT(e3 / e4, 8.0);
  EXPECT_LT(e3 / e4, 12.0);
}

TEST(OneJoint, RevoluteUnderConstantMomentMatchesClosedForm) {
  const double r = 0.5;
  const TwinParameters p;
  const double J = p.I_main_kgm2 + p.m_main_kg * r * r;
  const double b = p.d_joint + p.d_cart_p_Nspm * r * r + p.d_cart_theta_Nmsprad;
  Vector6d w = Vector6d::Zero();
  w[5] = 2.0;  // moment about z at E
  checkConvergence(oneJointModel(JointType::kRevolute, r), {JointType::kRevolute, J, b, w, 2.0});
}

TEST(OneJoint, RevoluteUnderTangentialForceMatchesClosedForm) {
  // A force along y at E, 0.5 m out along x: tau = 0.5 * f_y (the arm stays near q = 0 only for
  // small angles, so the force is re-aimed each step along the tangent).
  const double r = 0.5;
  const TwinParameters p;
  const double J = p.I_main_kgm2 + p.m_main_kg * r * r;
  const double b = p.d_joint + p.d_cart_p_Nspm * r * r + p.d_cart_theta_Nmsprad;
  auto model = oneJointModel(JointType::kRevolute, r);
  auto engine = makeSimbodyEngine(model, p);
  const double f = 4.0, dt = 1e-4, T = J / b;
  for (int k = 1; k <= 20000; ++k) {
    const double q = engine->getQ()[0];
    Vector6d w = Vector6d::Zero();
    w.head<3>() = f * Eigen::Vector3d(-std::sin(q), std::cos(q), 0);
    engine->step(dt, w);
  }
  const double t = 2.0, tau = f * r;
  EXPECT_NEAR(engine->getQ()[0], tau / b * (t - T * (1 - std::exp(-t / T))), 2e-4);
}

TEST(OneJoint, PrismaticUnderConstantForceMatchesClosedForm) {
  const TwinParameters p;
  const double m = p.m_main_kg;
  const double b = p.d_joint + p.d_cart_p_Nspm;
  Vector6d w = Vector6d::Zero();
  w[2] = 10.0;  // along the slider axis z
  w[0] = 50.0;  // perpendicular: taken by the joint, no motion
  checkConvergence(oneJointModel(JointType::kPrismatic, 0.2),
                   {JointType::kPrismatic, m, b, w, 10.0});
}

}  // namespace
}  // namespace haptictwin
