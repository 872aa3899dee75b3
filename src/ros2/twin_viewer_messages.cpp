#include "twin_viewer_messages.hpp"

#include "dds_sequence.hpp"
#include "ros2_messages.hpp"

namespace haptictwin::detail {

TwinViewerMessages::TwinViewerMessages(std::shared_ptr<const RobotModel> twin,
                                       const std::string& twin_urdf, const Eigen::Isometry3d& X_HR,
                                       const std::string& base_frame, const std::string& tf_prefix)
    : twin_(std::move(twin)),
      X_HR_(X_HR),
      base_frame_(base_frame),
      links_(placeUrdfLinks(*twin_, twin_urdf, 1.0)),
      q_(Eigen::VectorXd::Zero(twin_->getNumJoints())) {
  const auto n = static_cast<std::size_t>(twin_->getNumJoints());
  for (const Joint& joint : twin_->getJoints()) joint_names_.push_back(joint.name);
  for (std::string& name : joint_names_) name_pointers_.push_back(name.data());
  position_.assign(n, 0.0);
  velocity_.assign(n, 0.0);
  joint_state_.header_.frame_id_ = const_cast<char*>("");
  pointSequence(joint_state_.name_, name_pointers_);
  pointSequence(joint_state_.position_, position_);
  pointSequence(joint_state_.velocity_, velocity_);

  for (const LinkPlacement& link : links_) child_frames_.push_back(tf_prefix + link.link);
  transforms_.resize(links_.size());
  for (std::size_t i = 0; i < links_.size(); ++i) {
    transforms_[i].header_.frame_id_ = base_frame_.data();
    transforms_[i].child_frame_id_ = child_frames_[i].data();
  }
  pointSequence(tf_.transforms_, transforms_);
}

void TwinViewerMessages::update(const double* q, const double* qd,
                                const builtin_interfaces_msg_dds__Time_& stamp) {
  const int n = twin_->getNumJoints();
  for (int i = 0; i < n; ++i) {
    position_[static_cast<std::size_t>(i)] = q[i];
    velocity_[static_cast<std::size_t>(i)] = qd[i];
    q_[i] = q[i];
  }
  joint_state_.header_.stamp_ = stamp;
  const std::vector<Eigen::Isometry3d> X_RC = twin_->calcBodyPoses(q_);
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const LinkPlacement& link = links_[i];
    const Eigen::Isometry3d X_RB =
        link.body < 0 ? Eigen::Isometry3d::Identity() : X_RC[static_cast<std::size_t>(link.body)];
    transforms_[i].header_.stamp_ = stamp;
    setTransform(X_HR_ * X_RB * link.X_BL, transforms_[i].transform_);
  }
}

}  // namespace haptictwin::detail
