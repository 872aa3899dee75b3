// The checks of what the node publishes for viewers: its JointState names the twin's joints in
// order, its /tf places prefix + each of the twin's links in the base frame H where the twin's FK
// at that JointState and X_HR put it, and its robot description is a URDF that parses into the
// twin's chain. Each check counts passes and failures and keeps its first failure's text.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "haptictwin/model/robot_model.hpp"
#include "sensor_msgs/msg/dds_/JointState_.h"
#include "std_msgs/msg/dds_/String_.h"
#include "tf2_msgs/msg/dds_/TFMessage_.h"

namespace haptictwin::peer {

struct CheckCount {
  std::uint64_t passed = 0, failed = 0;
  std::string first_failure;
  void pass() { ++passed; }
  void fail(const std::string& why);
  nlohmann::json toJson() const;
};

/// A link of the twin on /tf: its frame (prefix + URDF link) and its pose in R at q.
struct TwinLink {
  std::string frame;
  int body = -1;  ///< -1: the base R; else the moving body whose frame it is
  bool tip = false;
};

class TwinChecks {
 public:
  /// The poses on /tf must match within tolerance_m (m) and tolerance_rad (rad).
  TwinChecks(std::shared_ptr<const RobotModel> twin, const Eigen::Isometry3d& X_HR,
             std::string base_frame, const std::string& tf_prefix, double tolerance_m = 1e-9,
             double tolerance_rad = 1e-9);

  void onJointState(const sensor_msgs_msg_dds__JointState_& m);
  void onTf(const tf2_msgs_msg_dds__TFMessage_& m);
  void onDescription(const std_msgs_msg_dds__String_& m);

  const CheckCount& jointStates() const { return joint_states_; }
  const CheckCount& tf() const { return tf_; }
  const CheckCount& description() const { return description_; }
  /// TF messages still waiting for their JointState at exit (neither passed nor failed).
  std::size_t getPendingTf() const { return pending_.size(); }

 private:
  // One /tf message: each frame's pose in H (composed through its parents), or why not.
  struct TfPoses {
    std::vector<Eigen::Isometry3d> X_H_link;  // per links_ entry
    std::string error;
    int unmatched = 0;  // JointStates it was tried against
  };
  TfPoses composeTf(const tf2_msgs_msg_dds__TFMessage_& m) const;
  /// "" when `tf` matches the twin at q, else what differs.
  std::string compare(const TfPoses& tf, const Eigen::VectorXd& q) const;
  void retryPending();

  std::shared_ptr<const RobotModel> twin_;
  Eigen::Isometry3d X_HR_;
  std::string base_frame_;
  std::vector<TwinLink> links_;
  double tolerance_m_, tolerance_rad_;
  std::deque<Eigen::VectorXd> recent_q_;  // the newest JointStates' positions
  std::deque<TfPoses> pending_;           // /tf messages whose JointState has not come yet
  CheckCount joint_states_, tf_, description_;
};

}  // namespace haptictwin::peer
