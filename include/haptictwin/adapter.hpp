// The thin adapter between the haptic robot and the twin (paper eq. 3, 4, 23): one function per
// frame change. Wrenches are [force (N); moment (N m)].
#pragma once

#include "haptictwin/types.hpp"

namespace haptictwin {

/// Eq. 3: re-expresses a wrench applied at F from frame H in frame R (same point F).
/// R_RH is the orientation of H in R.
Vector6d reexpressWrench_H_to_R(const Eigen::Matrix3d& R_RH, const Vector6d& wrench_F_H);

/// Eq. 4: shifts a wrench (expressed in R) from its point of application F to E, for rigidly
/// linked E and F: f_E = f_F, m_E = m_F + p_EF x f_F. p_EF_R is the position of F from E,
/// expressed in R (m).
Vector6d shiftWrench_F_to_E(const Vector6d& wrench_F_R, const Eigen::Vector3d& p_EF_R);

/// Eq. 3 and 4 together: measured wrench at F in H -> wrench at E in R, given the placement of
/// the twin in the haptic robot (X_HR), the handle offset (X_EF) and the current pose X_RE.
Vector6d calcWrench_E_R(const Vector6d& wrench_F_H, const Eigen::Isometry3d& X_HR,
                        const Eigen::Isometry3d& X_RE, const Eigen::Isometry3d& X_EF);

/// Eq. 23: the flange setpoint for the haptic robot, X_HF* = X_HR X_RE X_EF.
Eigen::Isometry3d calcX_HF_setpoint(const Eigen::Isometry3d& X_HR, const Eigen::Isometry3d& X_RE,
                                    const Eigen::Isometry3d& X_EF);

}  // namespace haptictwin
