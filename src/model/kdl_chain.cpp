#include "kdl_chain.hpp"

namespace haptictwin {

KDL::Vector toKdlVector(const Eigen::Vector3d& v) {
  return KDL::Vector(v.x(), v.y(), v.z());
}

KDL::Frame toKdlFrame(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    toKdlVector(X.translation()));
}

Eigen::Isometry3d fromKdlFrame(const KDL::Frame& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = X.M(r, c);
    out.translation()(r) = X.p(r);
  }
  return out;
}

KDL::Chain buildKdlChain(const RobotModel& model, const std::vector<BodyInertia>& inertia) {
  KDL::Chain chain;
  const int n = model.getNumJoints();
  chain.addSegment(KDL::Segment(model.getBaseLink(), KDL::Joint(KDL::Joint::Fixed),
                                toKdlFrame(model.getJoint(0).X_PJ)));
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.getJoint(i);
    const Eigen::Isometry3d& X_CiNext = i + 1 < n ? model.getJoint(i + 1).X_PJ : model.getX_CE();
    const KDL::Joint::JointType type =
        j.type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
    const KDL::Joint joint(j.name, KDL::Vector::Zero(), toKdlVector(j.axis), type);
    if (inertia.empty()) {
      chain.addSegment(KDL::Segment(j.child_link, joint, toKdlFrame(X_CiNext)));
      continue;
    }
    const BodyInertia& b = inertia[static_cast<size_t>(i)];
    const Eigen::Matrix3d& I = b.I_com;
    const KDL::RigidBodyInertia inertia_C(
        b.mass_kg, toKdlVector(b.p_com),
        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(j.child_link, joint, toKdlFrame(X_CiNext),
                                  toKdlFrame(X_CiNext.inverse()) * inertia_C));
  }
  return chain;
}

void toKdlJoints(const Eigen::VectorXd& q, KDL::JntArray& out) {
  for (Eigen::Index i = 0; i < q.size(); ++i) out(static_cast<unsigned>(i)) = q(i);
}

}  // namespace haptictwin
