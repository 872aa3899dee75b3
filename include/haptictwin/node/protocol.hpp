// The binary UDP protocol between haptictwin-node (the real-time twin loop) and a device-side
// process that runs beside a real haptic robot's driver: the device streams the force/torque
// sensor reading and the actual flange pose (SensorPacket), the node answers with flange pose
// setpoints (SetpointPacket). docs/protocol.md is the byte-level specification.
//
// Protocol version 1. Every field is little-endian whatever the host; f64 is IEEE 754 binary64.
// Every packet starts with the same 16-byte header:
//   offset 0  u32 magic    0x4E575448 (the bytes "HTWN")
//   offset 4  u16 version  kProtocolVersion
//   offset 6  u16 type     PacketType
//   offset 8  u64 sequence per sender, +1 per packet sent, starting at 1
//
// encode(), decode(), peekType() and SequenceFilter never allocate or throw: they are called
// once per cycle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "haptictwin/types.hpp"

namespace haptictwin {

inline constexpr std::uint32_t kMagic = 0x4E575448;  ///< "HTWN" when written little-endian
inline constexpr std::uint16_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderSize = 16;           ///< bytes
inline constexpr std::size_t kSensorPacketSize = 144;    ///< bytes, type 1
inline constexpr std::size_t kSetpointPacketSize = 360;  ///< bytes, type 2
/// The largest packet of this version (bytes). A receive buffer must hold at least this much,
/// so that a truncated (oversize) datagram is reported larger than any valid packet.
inline constexpr std::size_t kMaxPacketSize = kSetpointPacketSize;
inline constexpr int kMaxPacketJoints = 16;

/// The header's type field.
enum class PacketType : std::uint16_t {
  kUnknown = 0,   ///< not a packet of this protocol version (never sent)
  kSensor = 1,    ///< SensorPacket, device -> node
  kSetpoint = 2,  ///< SetpointPacket, node -> device
};

/// Device -> node (type 1, kSensorPacketSize bytes): one force/torque sample and the robot's
/// actual flange pose at (about) the same instant.
struct SensorPacket {
  /// status bit 0: the robot accepts setpoints (it is powered, enabled and under streaming
  /// control).
  static constexpr std::uint32_t kDeviceReady = 1u << 0;
  /// status bit 1: the robot is in a protective/safety stop.
  static constexpr std::uint32_t kProtectiveStop = 1u << 1;
  /// status bit 2: the force/torque reading is invalid (sensor error, overload, stale data).
  static constexpr std::uint32_t kSensorFault = 1u << 2;

  /// Sender's packet counter: 1 for the first packet, +1 per packet sent.
  std::uint64_t sequence = 0;
  /// The device's monotonic clock when the wrench was sampled (ns). Not synchronised with the
  /// node's clock: only differences are meaningful (version 1 of the node does not read it).
  std::int64_t t_device_ns = 0;
  /// Raw (not tared) force/torque reading [force (N); moment (N m)], measured at the flange F,
  /// expressed in the haptic robot base H.
  Vector6d wrench_F_H = Vector6d::Zero();
  /// The robot's actual flange pose in its base (translation in m).
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  /// Bit set of kDeviceReady, kProtectiveStop, kSensorFault; other bits are reserved (0).
  std::uint32_t status = 0;
  /// Sequence of the last SetpointPacket the device received (0 if none): lets the node
  /// measure the round-trip latency.
  std::uint64_t echo_sequence = 0;
};

/// Node -> device (type 2, kSetpointPacketSize bytes): one flange pose setpoint, plus the twin's
/// joint state for logging and display on the device side.
struct SetpointPacket {
  /// Sender's packet counter: 1 for the first packet, +1 per packet sent.
  std::uint64_t sequence = 0;
  /// The node's monotonic clock when the setpoint was computed (ns).
  std::int64_t t_node_ns = 0;
  /// Flange pose setpoint in the haptic robot base H (translation in m).
  Eigen::Isometry3d X_HF_setpoint = Eigen::Isometry3d::Identity();
  /// What the node is doing: a NodeState value (node/haptic_device.hpp; 0 connecting,
  /// 1 ramping, 2 rendering, 3 frozen, 4 stopping, 5 taring). docs/protocol.md says what the
  /// device does in each.
  std::uint32_t node_state = 0;
  /// Number of twin joints in q, qd and limit, in [0, kMaxPacketJoints].
  int num_joints = 0;
  /// Twin joint positions (rad for revolute, m for prismatic joints); entries >= num_joints are
  /// sent as 0.
  std::array<double, kMaxPacketJoints> q{};
  /// Twin joint velocities (rad/s or m/s); entries >= num_joints are sent as 0.
  std::array<double, kMaxPacketJoints> qd{};
  /// LimitState of each joint as an int8 (-1 at lower, 0 free, +1 at upper); entries
  /// >= num_joints are sent as 0.
  std::array<std::int8_t, kMaxPacketJoints> limit{};
};

/// Writes the packet into buf (little-endian, header included, sequence as given) and returns
/// the number of bytes written: kSensorPacketSize, or 0 if capacity is smaller. The rotation is
/// sent as the unit quaternion (w >= 0) of X_HF.linear(), which must be a rotation matrix.
std::size_t encode(const SensorPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;

/// As above for a SetpointPacket: returns kSetpointPacketSize, or 0 if capacity is smaller or
/// num_joints is outside [0, kMaxPacketJoints]. Joint entries >= num_joints are written as 0.
std::size_t encode(const SetpointPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;

/// Why decode() rejected a datagram.
enum class DecodeStatus : std::uint8_t {
  kOk,             ///< valid; the output was written
  kWrongSize,      ///< shorter than a header, or not the exact size of its type
  kBadMagic,       ///< the first four bytes are not "HTWN"
  kWrongVersion,   ///< another protocol version
  kWrongType,      ///< a valid header of the other packet type
  kNotFinite,      ///< some f64 field is NaN or +-Inf
  kBadQuaternion,  ///< | |quat| - 1 | > kQuaternionNormTolerance
  kBadJointCount,  ///< num_joints > kMaxPacketJoints
  kBadLimitValue,  ///< a limit entry outside {-1, 0, +1}
};

/// Allowed deviation of a decoded quaternion's norm from 1; within it, decode() normalises.
inline constexpr double kQuaternionNormTolerance = 1e-6;

/// A short lower-case description of the status ("ok", "wrong size", ...); never null.
const char* toString(DecodeStatus status) noexcept;

/// Checks the datagram buf[0, len) and on success writes it into out; out is untouched unless
/// the result is kOk. Checks, in this order: size >= header, magic, version, type, exact size,
/// then (SetpointPacket) joint count and limit values, then finiteness of every f64, then the
/// quaternion norm. The decoded rotation is that of the normalised quaternion.
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, SensorPacket& out) noexcept;
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, SetpointPacket& out) noexcept;

/// The type announced by the header of buf[0, len): kUnknown if len < kHeaderSize, the magic
/// or version is wrong, or the type is neither 1 nor 2. Does not check the size.
PacketType peekType(const std::uint8_t* buf, std::size_t len) noexcept;

/// Decides which received packets of one sender to use: a packet is accepted only if its
/// sequence is greater than that of the last accepted one, so duplicates and packets overtaken
/// by newer ones (reordered, late) are dropped.
///
/// Sender restart rule: a sender that restarts counts from 1 again. A packet whose sequence is
/// more than restart_window below the last accepted one cannot be a reordered packet on any
/// sane network (at 1 kHz the default window is 64 ms of traffic), so it is taken as a restart:
/// it is accepted, counted by getNumRestarts(), and becomes the new reference (the new
/// session's skipped packets 1 .. seq-1 count as lost). A restart within the first
/// restart_window packets of a session is therefore not detected: those packets are dropped
/// as stale until the sequence passes the old one again, which loses at most restart_window
/// packets. reset() forgets the sender explicitly (call it on reconnection) so that the next
/// packet is accepted whatever its sequence. Sequence 0 is never sent and is always rejected.
class SequenceFilter {
 public:
  static constexpr std::uint64_t kDefaultRestartWindow = 64;

  explicit SequenceFilter(std::uint64_t restart_window = kDefaultRestartWindow) noexcept
      : restart_window_(restart_window) {}

  /// True if the packet with sequence seq should be used; updates the counters.
  bool accept(std::uint64_t seq) noexcept;

  /// Forgets the last accepted sequence and zeroes every counter.
  void reset() noexcept;

  /// Sequence of the last accepted packet (0 before the first one).
  std::uint64_t getLastSequence() const noexcept { return last_; }
  std::uint64_t getNumAccepted() const noexcept { return num_accepted_; }
  /// Rejected packets whose sequence equals the last accepted one.
  std::uint64_t getNumDuplicates() const noexcept { return num_duplicates_; }
  /// Rejected packets whose sequence is below the last accepted one (reordered or late).
  std::uint64_t getNumStale() const noexcept { return num_stale_; }
  /// Rejected packets with sequence 0.
  std::uint64_t getNumInvalid() const noexcept { return num_invalid_; }
  /// Number of accepted packets that skipped at least one sequence number.
  std::uint64_t getNumGaps() const noexcept { return num_gaps_; }
  /// Sum of the skipped sequence numbers: packets presumably lost (never accepted; a packet that
  /// arrives after a newer one was accepted is counted here and in getNumStale()).
  std::uint64_t getNumLost() const noexcept { return num_lost_; }
  /// Sender restarts detected (see the class comment).
  std::uint64_t getNumRestarts() const noexcept { return num_restarts_; }

 private:
  std::uint64_t restart_window_;
  std::uint64_t last_ = 0;
  std::uint64_t num_accepted_ = 0;
  std::uint64_t num_duplicates_ = 0;
  std::uint64_t num_stale_ = 0;
  std::uint64_t num_invalid_ = 0;
  std::uint64_t num_gaps_ = 0;
  std::uint64_t num_lost_ = 0;
  std::uint64_t num_restarts_ = 0;
};

}  // namespace haptictwin
