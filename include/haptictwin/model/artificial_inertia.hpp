// The artificial inertia distribution of paper IV-B.1, in one place so that every engine uses
// exactly the same one.
//
// Choice: moving body i (the links between joint i and joint i+1, fixed joints merged) carries
// m_other at the origin of its body frame C_i (the child-link frame of joint i, which lies on
// joint i's axis), with isotropic rotational inertia I_other about that point. The last moving
// body carries only m_main at E with isotropic I_main about E. URDF inertials are ignored: they
// are often missing or wrong, and the twin must feel the same whatever they say. The mass of
// body i sits on joint i's own axis: for a revolute joint it contributes only I_other to joint
// i, for a prismatic one its whole m_other (and no I_other); it adds inertia to every joint
// before it, which keeps H well-conditioned. It also adds to the mass felt at the handle
// (felt_mass.hpp, docs/twin-parameters.md).
#pragma once

#include <vector>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/twin_parameters.hpp"

namespace haptictwin {

/// Mass properties of one moving body, in its body frame C_i.
struct BodyInertia {
  double mass_kg = 0.0;
  /// Centre of mass p_CiCom expressed in C_i (m).
  Eigen::Vector3d p_com = Eigen::Vector3d::Zero();
  /// Rotational inertia about the centre of mass, expressed in C_i (kg m^2).
  Eigen::Matrix3d I_com = Eigen::Matrix3d::Zero();
};

/// One entry per moving body (= per joint), in chain order.
std::vector<BodyInertia> calcArtificialInertia(const RobotModel& model,
                                               const TwinParameters& params);

}  // namespace haptictwin
