// The haptic robot over ROS 2 (docs/ros2.md): a HapticDevice that is a DDS participant speaking
// ROS 2's wire conventions through Eclipse Cyclone DDS. It takes the wrench and the actual flange
// pose from their topics and publishes the flange target, the twin's joint states, its links on
// /tf and its URDF. The node's loop never calls into DDS: an I/O thread takes the samples and
// publishes, and hands data to and from the loop through lock-free buffers.
//
// Threads: a receive thread waits on a DDS waitset and takes every sample (one producer for the
// hand-off buffer whichever Cyclone thread delivered it; none of our work on Cyclone's own
// threads); a publisher thread sleeps on an eventfd that send() signals and does every
// dds_write. poll() and send() never call into DDS, allocate, lock or throw.
//
// What poll() reports (DeviceReading):
//  - fresh: a wrench sample was accepted since the previous poll AND the newest flange pose
//    arrived at most config.max_pose_age_s before now_ns (both CLOCK_MONOTONIC, the node's clock);
//  - t_ns: when the newest accepted wrench arrived; wrench_F_H: it, in H (kFlange: rotated by the
//    R_HF of the pose newest at its arrival, once); X_HF: that pose. The three are written only
//    when a new wrench was accepted since the previous poll (the reading is a sample, as over
//    UDP); a wrench that arrived before any pose is never fresh;
//  - valid and flags kDeviceReady: a wrench and a pose have both been accepted at least once;
//  - session_id: the DDS instance handle of the publisher of the newest accepted wrench (0 before
//    the first): constant while one sensor driver publishes, new when another writer (a
//    restarted driver) takes over, so the node starts over with a new ramp and tare, as after a
//    UDP device restart. 0 while the newest wrench is older than config.reconnect_timeout_s (a
//    dead driver ends the session); the next wrench gives the publisher's handle again;
//  - flags kSensorFault while more than one publisher is matched on the wrench topic: every
//    wrench is then refused (counted as multiple_publishers), so the node never starts or
//    freezes; exactly one sensor must publish.
// What send() publishes: the target PoseStamped (frame_id base_frame) for every command whose
// state is not kConnecting (ramping, rendering: the setpoint; frozen, stopping, taring: the held
// setpoint, exactly as the command carries it), with header.stamp = the header.stamp of the
// newest wrench sample poll() handed to the loop before this send(): the measurement this target
// answers (the test peer measures sensor -> target latency with it). The twin's JointState
// (stamp CLOCK_REALTIME) and /tf go at most config.viewer_rate_hz, by the commands' now_ns.
// Link counters (getLinkStats): received = wrench samples accepted, rejected = every refusal
// (also counted by reason: wrong_frame, missing_joints, non_finite, multiple_publishers),
// poses_received, sent =
// targets written, send_errors = targets or viewer messages dds_write refused plus commands
// dropped for a full hand-off ring (the publisher thread kCommandRingCapacity commands behind),
// viewer_published = JointState and TFMessage messages written.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/ros2/ros2_device_config.hpp"

namespace haptictwin {

class Ros2HapticDevice final : public HapticDevice {
 public:
  /// Commands send() can hand over before the publisher thread takes them (at 1 kHz: 0.25 s).
  static constexpr std::size_t kCommandRingCapacity = 256;
  /// A PoseStamped's quaternion q is refused (non_finite) when | |q|^2 - 1 | exceeds this (the
  /// tolerance tf2 uses to call a quaternion denormalised); within it, it is normalised.
  static constexpr double kMaxQuaternionNormSquaredError = 0.01;

  /// Creates the participant, topics, readers and writers and starts the I/O threads; publishes
  /// `twin_urdf` (the twin's robot description, as ros2_robot_description.hpp makes it: lengths
  /// already scaled, so /tf places its links with scale 1) once, reliable and transient-local.
  /// For pose_source kJointState it loads the haptic robot's model (loadHapticRobotModel).
  /// `twin` names the joints and links of the twin's JointState and /tf; X_HR places the twin's
  /// base R in H (m). Throws std::invalid_argument for a bad config, std::runtime_error naming
  /// the DDS call that failed (e.g. a domain that cannot be created: CYCLONEDDS_URI),
  /// ModelError for a haptic robot model that cannot be loaded. The domain: config.domain_id,
  /// else ROS_DOMAIN_ID (resolveRos2DomainId, ros2_domain.hpp): getDomainId().
  Ros2HapticDevice(const Ros2DeviceConfig& config, std::shared_ptr<const RobotModel> twin,
                   const std::string& twin_urdf, const Eigen::Isometry3d& X_HR);
  /// Stops both threads and deletes the participant (and every entity in it).
  ~Ros2HapticDevice() override;
  Ros2HapticDevice(const Ros2HapticDevice&) = delete;
  Ros2HapticDevice& operator=(const Ros2HapticDevice&) = delete;

  /// "ros2:<domain>".
  const char* getName() const override;
  /// The DDS domain the participant was created on: config.domain_id, else ROS_DOMAIN_ID, else
  /// 0, resolved once when the device was made (resolveRos2DomainId, ros2_domain.hpp).
  int getDomainId() const;
  /// The newest sample the I/O thread assembled (wrench + pose). Never allocates, blocks or throws.
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override;
  /// Hands the command to the I/O thread. Never allocates, blocks or throws.
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override;
  DeviceLinkStats getLinkStats() const override;
  /// Why no usable sample came (for the connect-timeout message; not real-time): which topics
  /// had no publisher or no valid sample, with the DDS names and what to check ("" if none).
  /// Per subscription (wrench, then pose), one line: the ROS topic, the DDS topic and type, the
  /// domain; "no publisher matched" with ROS_DOMAIN_ID, CYCLONEDDS_URI (and the reliability for a
  /// reliable reader) to check, or the publishers matched and the refusals (the frame_id seen,
  /// the joint missing, with the option to set: --ros2-sensor-frame or --ros2-base-frame); for
  /// the wrench, also after samples were taken, more than one publisher matched.
  std::string describeConnectFailure() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptictwin
