// The haptic robot over ROS 2 (docs/ros2.md): a HapticDevice that is a DDS participant speaking
// ROS 2's wire conventions through Eclipse Cyclone DDS. It takes the wrench and the actual flange
// pose from their topics and publishes the flange target, the twin's joint states, its links on
// /tf and its URDF. The node's loop never calls into DDS: an I/O thread takes the samples and
// publishes, and hands data to and from the loop through lock-free buffers.
#pragma once

#include <memory>
#include <string>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/ros2/ros2_device_config.hpp"

namespace haptictwin {

class Ros2HapticDevice final : public HapticDevice {
 public:
  /// Creates the participant, topics, readers and writers and starts the I/O thread; publishes
  /// `twin_urdf` (the twin's robot description, as ros2_robot_description.hpp makes it) once.
  /// `twin` names the joints and links of the twin's JointState and /tf; X_HR places the twin's
  /// base R in H (m). Throws std::invalid_argument for a bad config, std::runtime_error naming
  /// the DDS call that failed (e.g. a domain that cannot be created: CYCLONEDDS_URI).
  Ros2HapticDevice(const Ros2DeviceConfig& config, std::shared_ptr<const RobotModel> twin,
                   const std::string& twin_urdf, const Eigen::Isometry3d& X_HR);
  ~Ros2HapticDevice() override;
  Ros2HapticDevice(const Ros2HapticDevice&) = delete;
  Ros2HapticDevice& operator=(const Ros2HapticDevice&) = delete;

  /// "ros2:<domain>".
  const char* getName() const override;
  /// The newest sample the I/O thread assembled (wrench + pose). Never allocates, blocks or throws.
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override;
  /// Hands the command to the I/O thread. Never allocates, blocks or throws.
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override;
  DeviceLinkStats getLinkStats() const override;
  /// Why no usable sample came (for the connect-timeout message; not real-time): which topics
  /// had no publisher or no valid sample, with the DDS names and what to check ("" if none).
  std::string describeConnectFailure() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptictwin
