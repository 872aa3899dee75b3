// The haptic robot as the real-time node sees it: a source of force/torque readings and actual
// flange poses, and a sink of flange pose setpoints. Implementations: SimulatedHapticDevice (in
// process) and UdpHapticDevice (docs/protocol.md, for a bridge beside a real robot's driver).
#pragma once

#include <array>
#include <cstdint>
#include <ostream>

#include "haptictwin/node/link_session.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

/// The node's state, also sent to the device with every setpoint (docs/protocol.md).
enum class NodeState : std::uint32_t {
  kConnecting = 0,  ///< waiting for the first reading; the setpoint is not valid yet
  kRamping = 1,     ///< moving the haptic robot to the twin's initial flange pose
  kRendering = 2,   ///< the twin follows the operator's wrench
  kFrozen = 3,      ///< no fresh sensor data: twin at rest, setpoint held
  kStopping = 4,    ///< the node is shutting down: setpoint held
  kTaring = 5,      ///< at the initial pose, estimating the sensor bias; setpoint held
};
const char* toString(NodeState state);
/// Writes toString(state) (for logs and test failures).
inline std::ostream& operator<<(std::ostream& out, NodeState state) {
  return out << toString(state);
}

/// Device status flags (protocol field `status`).
enum DeviceFlags : std::uint32_t {
  kDeviceReady = 1u << 0,     ///< the robot accepts setpoints
  kProtectiveStop = 1u << 1,  ///< the robot's own safety stopped it
  kSensorFault = 1u << 2,     ///< the force/torque sensor reports a fault
};

/// The newest data from the device at one poll.
struct DeviceReading {
  bool fresh = false;     ///< a new sample arrived since the previous poll
  std::int64_t t_ns = 0;  ///< when the newest sample arrived (node's CLOCK_MONOTONIC, ns)
  /// Raw reading at F in H [N; N m], in the sensor's own convention (SensorReports,
  /// wrench_sign.hpp): HapticNode turns it into the applied one right after poll().
  Vector6d wrench_F_H = Vector6d::Zero();
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();  ///< actual flange pose (m)
  std::uint32_t flags = 0;                                 ///< DeviceFlags
  bool valid = false;                                      ///< at least one sample has ever arrived
  /// The device session the newest sample belongs to (0: none, e.g. the link's session ended).
  /// A change means the device restarted (a new session, docs/protocol.md): the node starts
  /// over from connecting, with a new ramp and tare. SimulatedHapticDevice keeps it constant.
  std::uint64_t session_id = 0;
};

/// The node's output of one cycle.
struct DeviceCommand {
  static constexpr int kMaxJoints = 16;
  Eigen::Isometry3d X_HF_setpoint = Eigen::Isometry3d::Identity();  ///< flange setpoint in H (m)
  NodeState state = NodeState::kConnecting;
  int num_joints = 0;                           ///< twin state for the device's display and logs
  std::array<double, kMaxJoints> q{}, qd{};     ///< rad or m, rad/s or m/s
  std::array<std::int8_t, kMaxJoints> limit{};  ///< -1, 0, +1 (LimitState)
};

/// Counters a device keeps about its link (the UDP link's come from its NodeLinkSession).
struct DeviceLinkStats {
  std::uint64_t received = 0;  ///< samples accepted
  std::uint64_t rejected = 0;  ///< malformed datagrams (wrong size, version, NaN ...)
  std::uint64_t duplicates = 0, stale = 0, lost = 0;  ///< by sequence number, within a session
  /// Datagrams from an address other than the device's (UDP: the node's socket is connected,
  /// so the kernel drops them first and counts them machine-wide, as UDP NoPorts).
  std::uint64_t foreign = 0;
  std::uint64_t sent = 0, send_errors = 0;  ///< setpoints only (Hellos: hello_send_errors)
  /// Hellos the socket failed to send (UDP only): with no device listening, each one after the
  /// first fails with ECONNREFUSED (the connected socket hears the ICMP port unreachable).
  std::uint64_t hello_send_errors = 0;
  /// Every rejected datagram by reason, and the malformed ones by DecodeStatus (UDP only).
  LinkRejectCounts rejects;
  std::uint64_t sessions_started = 0, sessions_ended = 0, hellos = 0;  ///< UDP only
  /// Sessions the node ended itself, no sample taken for its reconnect timeout (UDP only).
  std::uint64_t reconnects = 0;
  /// Refusals the device sent us, by RefuseReason (UDP only).
  std::array<std::uint64_t, kMaxRefuseReason + 1> refusals{};
  /// Cycles whose drain stopped at its bound with datagrams still queued (a flood), and the
  /// datagrams the kernel dropped for a full receive queue (SO_RXQ_OVFL). UDP only.
  std::uint64_t drain_limited = 0, kernel_drops = 0;
  /// The receive buffer the kernel granted (bytes, SO_RCVBUF; kReceiveBufferRequest_bytes
  /// asked) and the drain bound it gives (datagrams per poll). UDP only.
  std::uint64_t receive_buffer_bytes = 0, drain_bound = 0;
  /// ROS 2 only (docs/ros2.md): flange pose samples taken (JointState or PoseStamped); samples
  /// refused for their header.frame_id (a wrench not from the sensor frame, a pose not in the base
  /// frame); JointStates lacking a joint of the haptic robot's model; samples with a non-finite
  /// value or a quaternion far from unit length. Each refusal also counts in `rejected`.
  std::uint64_t poses_received = 0, wrong_frame = 0, missing_joints = 0, non_finite = 0;
  /// ROS 2 only: wrench samples refused while more than one publisher was matched on the wrench
  /// topic (also counted in `rejected`; the readings meanwhile carry kSensorFault).
  std::uint64_t multiple_publishers = 0;
  /// ROS 2 only: the twin's JointState and /tf messages published for viewers.
  std::uint64_t viewer_published = 0;
};

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  /// "simulated" or "udp:HOST:PORT".
  virtual const char* getName() const = 0;
  /// Called once per cycle at now_ns: drains what arrived and returns the newest sample.
  /// Never allocates, blocks or throws.
  virtual void poll(std::int64_t now_ns, DeviceReading& reading) noexcept = 0;
  /// Sends this cycle's command. Never allocates, blocks or throws.
  virtual void send(std::int64_t now_ns, const DeviceCommand& command) noexcept = 0;
  virtual DeviceLinkStats getLinkStats() const = 0;
};

}  // namespace haptictwin
