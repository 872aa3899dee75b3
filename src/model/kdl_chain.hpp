// A RobotModel as a KDL chain: the one conversion of our kinematics to KDL, used by the reference
// engine (with the artificial inertia) and by the haptic robot's IK (kinematics only).
#pragma once

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <vector>

#include "haptictwin/model/artificial_inertia.hpp"
#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

KDL::Vector toKdlVector(const Eigen::Vector3d& v);
KDL::Frame toKdlFrame(const Eigen::Isometry3d& X);
Eigen::Isometry3d fromKdlFrame(const KDL::Frame& X);

/// The chain starts with a fixed segment R -> J_1 (joint 1's frame). Segment i then holds
/// joint i, turning (or sliding) about the URDF axis through the origin of J_i, and its tip is
/// the next joint frame J_{i+1} (or E after the last joint). KDL joints are therefore always
/// created with a zero origin, which every KDL version reads the same way. With `inertia`
/// (one per moving body, in C_i as calcArtificialInertia() gives it) each segment carries its
/// body's inertia, moved into the segment's tip frame as KDL expects; empty: none.
KDL::Chain buildKdlChain(const RobotModel& model, const std::vector<BodyInertia>& inertia = {});

/// q (rad or m, chain order) into `out` (sized to q).
void toKdlJoints(const Eigen::VectorXd& q, KDL::JntArray& out);

}  // namespace haptictwin
