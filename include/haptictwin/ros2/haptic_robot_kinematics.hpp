// The haptic robot's actual flange pose X_HF from its joint positions, as a ROS 2 driver
// publishes them (sensor_msgs/JointState): joints matched to the haptic robot's model by name,
// forward kinematics from its base link H to its flange link F with the existing model code.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/ros2/ros2_device_config.hpp"

namespace haptictwin {

/// The TF frame name a ROS 2 driver gives the base link H of `model` (as loadHapticRobotModel
/// loads it): the link's own name, except for the built-in ur16e's base_link. That link is UR's
/// DH base, which ur_description names `base` (its `base_link` is yawed by pi from it, so a pose
/// or target in `base_link` would be turned half a revolution): the name is "base". The device
/// refuses a config.base_frame other than this name (the pi-yaw hazard).
std::string rosBaseFrameName(const RobotModel& model);

/// With the joint-states pose source the FK gives X_HF in `model`'s base, so the targets must name
/// that frame, or a controller would place them in another one (ur_description's base_link: yawed
/// by pi). Throws std::invalid_argument naming base_frame, both frames and the fix when
/// config.base_frame is not rosBaseFrameName(model). The device and the node's parse call it.
void checkBaseFrame(const Ros2DeviceConfig& config, const RobotModel& model);

/// Joint positions by name -> X_HF. Not real-time (the device's I/O thread calls it).
class HapticRobotKinematics {
 public:
  explicit HapticRobotKinematics(std::shared_ptr<const RobotModel> model);

  /// What one JointState gave.
  enum class Result { kOk, kMissingJoint, kNonFinite };

  /// `names[i]` has position `positions[i]` (i < count; a name without a position counts as
  /// absent). Every joint of the model must be present (any order; other names are ignored)
  /// with a finite position (rad or m). kOk: X_HF is the flange pose in the base frame (m);
  /// otherwise X_HF is untouched and `missing` names the first joint lacking (kMissingJoint).
  Result calcX_HF(const char* const* names, std::size_t name_count, const double* positions,
                  std::size_t position_count, Eigen::Isometry3d& X_HF, std::string* missing);

  const RobotModel& getModel() const { return *model_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  Eigen::VectorXd q_;
};

}  // namespace haptictwin
