// Internal: the ROS 2 messages' C types (idlc, ros2/) to and from Eigen. Units as in ROS: m,
// unit quaternions (x, y, z, w), N and N m, stamps in s + ns since the epoch.
#pragma once

#include <Eigen/Geometry>

#include "builtin_interfaces/msg/dds_/Time_.h"
#include "geometry_msgs/msg/dds_/Pose_.h"
#include "geometry_msgs/msg/dds_/Transform_.h"
#include "geometry_msgs/msg/dds_/Wrench_.h"
#include "haptictwin/types.hpp"

namespace haptictwin::detail {

/// The quaternion of a pose (not normalised).
inline Eigen::Quaterniond toQuaternion(const geometry_msgs_msg_dds__Quaternion_& q) {
  return Eigen::Quaterniond(q.w_, q.x_, q.y_, q.z_);
}

inline void setQuaternion(const Eigen::Quaterniond& in, geometry_msgs_msg_dds__Quaternion_& q) {
  q.x_ = in.x();
  q.y_ = in.y();
  q.z_ = in.z();
  q.w_ = in.w();
}

/// position + orientation (normalised) -> X (m).
inline Eigen::Isometry3d toIsometry(const geometry_msgs_msg_dds__Pose_& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = toQuaternion(pose.orientation_).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position_.x_, pose.position_.y_, pose.position_.z_);
  return X;
}

inline void setPose(const Eigen::Isometry3d& X, geometry_msgs_msg_dds__Pose_& pose) {
  pose.position_.x_ = X.translation().x();
  pose.position_.y_ = X.translation().y();
  pose.position_.z_ = X.translation().z();
  setQuaternion(Eigen::Quaterniond(X.rotation()), pose.orientation_);
}

inline void setTransform(const Eigen::Isometry3d& X, geometry_msgs_msg_dds__Transform_& t) {
  t.translation_.x_ = X.translation().x();
  t.translation_.y_ = X.translation().y();
  t.translation_.z_ = X.translation().z();
  setQuaternion(Eigen::Quaterniond(X.rotation()), t.rotation_);
}

/// [force; torque] (N; N m).
inline Vector6d toVector6d(const geometry_msgs_msg_dds__Wrench_& w) {
  Vector6d out;
  out << w.force_.x_, w.force_.y_, w.force_.z_, w.torque_.x_, w.torque_.y_, w.torque_.z_;
  return out;
}

/// CLOCK_REALTIME now as a ROS time (the stamps viewers expect).
builtin_interfaces_msg_dds__Time_ realtimeStamp() noexcept;

}  // namespace haptictwin::detail
