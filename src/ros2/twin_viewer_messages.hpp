// Internal: the twin for ROS 2 viewers, as reusable messages: its sensor_msgs/JointState (the
// twin's joint names) and a tf2_msgs/TFMessage with one transform per URDF link (the visual
// model's link-to-body assignment, placeUrdfLinks), placed in the haptic robot's base frame H
// through X_HR. Built once; update() only writes numbers.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/visual/visual_model.hpp"
#include "sensor_msgs/msg/dds_/JointState_.h"
#include "tf2_msgs/msg/dds_/TFMessage_.h"

namespace haptictwin::detail {

class TwinViewerMessages {
 public:
  /// `twin_urdf`: the twin's URDF with its lengths already scaled (makeRobotDescription); frames
  /// are `base_frame` (H) and `tf_prefix` + link name.
  TwinViewerMessages(std::shared_ptr<const RobotModel> twin, const std::string& twin_urdf,
                     const Eigen::Isometry3d& X_HR, const std::string& base_frame,
                     const std::string& tf_prefix);
  TwinViewerMessages(const TwinViewerMessages&) = delete;
  TwinViewerMessages& operator=(const TwinViewerMessages&) = delete;

  /// q, qd: the twin's joints (rad or m, rad/s or m/s, getNumJoints() each); stamp both.
  void update(const double* q, const double* qd, const builtin_interfaces_msg_dds__Time_& stamp);

  int getNumJoints() const { return twin_->getNumJoints(); }
  const sensor_msgs_msg_dds__JointState_& getJointState() const { return joint_state_; }
  const tf2_msgs_msg_dds__TFMessage_& getTf() const { return tf_; }

 private:
  std::shared_ptr<const RobotModel> twin_;
  Eigen::Isometry3d X_HR_;
  std::string base_frame_;
  std::vector<LinkPlacement> links_;
  std::vector<std::string> joint_names_, child_frames_;
  std::vector<char*> name_pointers_;
  std::vector<double> position_, velocity_;
  std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms_;
  Eigen::VectorXd q_;
  sensor_msgs_msg_dds__JointState_ joint_state_{};
  tf2_msgs_msg_dds__TFMessage_ tf_{};
};

}  // namespace haptictwin::detail
