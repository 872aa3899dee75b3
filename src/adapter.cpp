#include "haptictwin/adapter.hpp"

namespace haptictwin {

Vector6d reexpressWrench_H_to_R(const Eigen::Matrix3d& R_RH, const Vector6d& wrench_F_H) {
  Vector6d wrench_F_R;
  wrench_F_R.head<3>() = R_RH * wrench_F_H.head<3>();
  wrench_F_R.tail<3>() = R_RH * wrench_F_H.tail<3>();
  return wrench_F_R;
}

Vector6d shiftWrench_F_to_E(const Vector6d& wrench_F_R, const Eigen::Vector3d& p_EF_R) {
  Vector6d wrench_E_R;
  wrench_E_R.head<3>() = wrench_F_R.head<3>();
  wrench_E_R.tail<3>() = wrench_F_R.tail<3>() + p_EF_R.cross(wrench_F_R.head<3>());
  return wrench_E_R;
}

Vector6d calcWrench_E_R(const Vector6d& wrench_F_H, const Eigen::Isometry3d& X_HR,
                        const Eigen::Isometry3d& X_RE, const Eigen::Isometry3d& X_EF) {
  const Eigen::Matrix3d R_RH = X_HR.linear().transpose();
  const Eigen::Vector3d p_EF_R = X_RE.linear() * X_EF.translation();
  return shiftWrench_F_to_E(reexpressWrench_H_to_R(R_RH, wrench_F_H), p_EF_R);
}

Eigen::Isometry3d calcX_HF_setpoint(const Eigen::Isometry3d& X_HR, const Eigen::Isometry3d& X_RE,
                                    const Eigen::Isometry3d& X_EF) {
  return X_HR * X_RE * X_EF;
}

}  // namespace haptictwin
