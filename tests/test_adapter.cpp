// Eq. 3, 4 and 23 against hand-computed cases, and the power balance of the wrench shift.
#include <gtest/gtest.h>

#include <random>

#include "haptictwin/adapter.hpp"

namespace haptictwin {
namespace {

Eigen::Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix();
}
Eigen::Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix();
}

Vector6d wrench(double fx, double fy, double fz, double mx, double my, double mz) {
  Vector6d w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

TEST(Adapter, Eq3ReexpressesForceAndMomentByTheSameRotation) {
  // H is R turned +90 deg about z: H's x axis is R's y axis.
  const Eigen::Matrix3d R_RH = rotZ(M_PI / 2);
  const Vector6d w_R = reexpressWrench_H_to_R(R_RH, wrench(1, 0, 0, 0, 2, 3));
  EXPECT_TRUE(w_R.isApprox(wrench(0, 1, 0, -2, 0, 3), 1e-15)) << w_R.transpose();
}

TEST(Adapter, Eq4AddsTheMomentOfTheForceAboutE) {
  // 10 N along z at F, F 0.1 m along x from E: m_E = p_EF x f = (0, -1, 0) N m.
  const Vector6d w_E = shiftWrench_F_to_E(wrench(0, 0, 10, 0.5, 0, 0), {0.1, 0, 0});
  EXPECT_TRUE(w_E.isApprox(wrench(0, 0, 10, 0.5, -1, 0), 1e-15)) << w_E.transpose();
}

TEST(Adapter, Eq3And4TogetherUseTheHandleOffsetRotatedIntoR) {
  Eigen::Isometry3d X_HR = Eigen::Isometry3d::Identity();
  X_HR.linear() = rotZ(M_PI / 2);
  X_HR.translation() << 1, 2, 3;  // translation of R in H plays no role for the wrench
  Eigen::Isometry3d X_RE = Eigen::Isometry3d::Identity();
  X_RE.linear() = rotX(M_PI / 2);
  X_RE.translation() << 0.3, 0, 0;
  Eigen::Isometry3d X_EF = Eigen::Isometry3d::Identity();
  X_EF.translation() << 0, 0, 0.2;  // p_EF_E; in R: Rx(90) (0, 0, 0.2) = (0, -0.2, 0)
  // f_H = (1, 0, 5) -> f_R = Rz(-90) f_H = (0, -1, 5); m_E = (0, -0.2, 0) x (0, -1, 5) = (-1, 0, 0)
  const Vector6d w_E = calcWrench_E_R(wrench(1, 0, 5, 0, 0, 0), X_HR, X_RE, X_EF);
  EXPECT_TRUE(w_E.isApprox(wrench(0, -1, 5, -1, 0, 0), 1e-14)) << w_E.transpose();
}

TEST(Adapter, Eq23ComposesPlacementPoseAndHandle) {
  Eigen::Isometry3d X_HR = Eigen::Isometry3d::Identity();
  X_HR.linear() = rotZ(M_PI / 2);
  X_HR.translation() << 1, 0, 0;
  Eigen::Isometry3d X_RE = Eigen::Isometry3d::Identity();
  X_RE.translation() << 0.5, 0, 0;
  Eigen::Isometry3d X_EF = Eigen::Isometry3d::Identity();
  X_EF.translation() << 0, 0, 0.1;
  const Eigen::Isometry3d X_HF = calcX_HF_setpoint(X_HR, X_RE, X_EF);
  EXPECT_TRUE(X_HF.translation().isApprox(Eigen::Vector3d(1, 0.5, 0.1), 1e-15))
      << X_HF.translation().transpose();
  EXPECT_TRUE(X_HF.linear().isApprox(rotZ(M_PI / 2), 1e-15));
}

TEST(Adapter, ShiftedWrenchDeliversTheSamePowerForAnyRigidMotion) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  for (int k = 0; k < 100; ++k) {
    const Vector6d w_F = Vector6d::NullaryExpr([&](Eigen::Index) { return n(rng); });
    const Eigen::Vector3d p_EF(n(rng), n(rng), n(rng));
    const Eigen::Vector3d v_E(n(rng), n(rng), n(rng)), omega(n(rng), n(rng), n(rng));
    const Eigen::Vector3d v_F = v_E + omega.cross(p_EF);
    const Vector6d w_E = shiftWrench_F_to_E(w_F, p_EF);
    const double power_F = w_F.head<3>().dot(v_F) + w_F.tail<3>().dot(omega);
    const double power_E = w_E.head<3>().dot(v_E) + w_E.tail<3>().dot(omega);
    EXPECT_NEAR(power_F, power_E, 1e-12);
  }
}

}  // namespace
}  // namespace haptictwin
