// The binary UDP protocol between haptictwin-node (the real-time twin loop) and a device-side
// process that runs beside a real haptic robot's driver: the device streams the force/torque
// sensor reading and the actual flange pose (SensorPacket), the node answers with flange pose
// setpoints (SetpointPacket); a handshake (Hello, Welcome, Refuse) binds one node to one device
// for a session. docs/protocol.md is the byte-level specification and states the threat model.
//
// Protocol version 2. Every field is little-endian whatever the host; f64 is IEEE 754 binary64.
// Every packet starts with the same 24-byte header:
//   offset 0  u32 magic    0x4E575448 (the bytes "HTWN")
//   offset 4  u16 version  kProtocolVersion
//   offset 6  u8  type     PacketType
//   offset 7  u8  flags    kFlagTagged: a kTagSize-byte HMAC-SHA256 tag follows the packet
//   offset 8  u64 session  chosen by the device (random, non-zero); 0 in Hello
//   offset 16 u64 sequence per sender and session, +1 per packet sent, starting at 1
//
// encode() writes a packet without its tag (flags 0); PacketAuthenticator (packet_auth.hpp)
// seals it (sets kFlagTagged, appends the tag) and verifies received tags. decode() checks the
// layout, accepting either length (untagged, or tagged with the flag set), but never the tag.
// The session and sequence rules (who is bound, replay protection) are in link_session.hpp.
//
// encode(), decode(), peekHeader() and SequenceFilter never allocate or throw: they are called
// once per datagram in the real-time cycle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "haptictwin/types.hpp"

namespace haptictwin {

inline constexpr std::uint32_t kMagic = 0x4E575448;  ///< "HTWN" when written little-endian
inline constexpr std::uint16_t kProtocolVersion = 2;
/// The version refused with its own status (DecodeStatus::kVersion1).
inline constexpr std::uint16_t kProtocolVersion1 = 1;
inline constexpr std::size_t kHeaderSize = 24;        ///< bytes
inline constexpr std::size_t kHeaderFlagsOffset = 7;  ///< byte offset of the header's flags
inline constexpr std::size_t kTagSize = 32;    ///< bytes of HMAC-SHA256 after a tagged packet
inline constexpr std::size_t kNonceSize = 16;  ///< bytes of a Hello's nonce (echoed)
/// Sizes without the tag (bytes); a tagged packet is kTagSize longer.
inline constexpr std::size_t kSensorPacketSize = 152;    ///< type 1
inline constexpr std::size_t kSetpointPacketSize = 368;  ///< type 2
inline constexpr std::size_t kHelloPacketSize = 40;      ///< type 3
inline constexpr std::size_t kWelcomePacketSize = 40;    ///< type 4
inline constexpr std::size_t kRefusePacketSize = 48;     ///< type 5
/// The largest datagram of this version (bytes), a tagged SetpointPacket. A receive buffer must
/// hold at least this much, so that a truncated (oversize) datagram is reported larger than any
/// valid packet.
inline constexpr std::size_t kMaxPacketSize = kSetpointPacketSize + kTagSize;
inline constexpr int kMaxPacketJoints = 16;

/// Header flags bit 0: a kTagSize-byte HMAC-SHA256 tag over every byte before it follows the
/// packet. The other bits are reserved: a datagram with one of them set is rejected.
inline constexpr std::uint8_t kFlagTagged = 1u << 0;

/// A Hello's random nonce (echoed by the Welcome or Refuse that answers it).
using Nonce = std::array<std::uint8_t, kNonceSize>;

/// The header's type field.
enum class PacketType : std::uint8_t {
  kUnknown = 0,   ///< not a packet of this protocol version (never sent)
  kSensor = 1,    ///< SensorPacket, device -> node
  kSetpoint = 2,  ///< SetpointPacket, node -> device
  kHello = 3,     ///< HelloPacket, node -> device: asks for a session
  kWelcome = 4,   ///< WelcomePacket, device -> node: grants one
  kRefuse = 5,    ///< RefusePacket, device -> node: says why not
};

/// The header as decoded (magic and version are constants and not stored).
struct PacketHeader {
  PacketType type = PacketType::kUnknown;
  std::uint8_t flags = 0;      ///< kFlagTagged or 0
  std::uint64_t session = 0;   ///< 0 only in Hello (and in some Refuse packets)
  std::uint64_t sequence = 0;  ///< per sender and session, from 1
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

  /// The session granted by the device's Welcome (non-zero).
  std::uint64_t session = 0;
  /// Sender's packet counter within the session: 1 for the first packet, +1 per packet sent.
  std::uint64_t sequence = 0;
  /// The device's monotonic clock when the wrench was sampled (ns). Not synchronised with the
  /// node's clock: only differences are meaningful (the node does not read it).
  std::int64_t t_device_ns = 0;
  /// Raw (not tared) force/torque reading [force (N); moment (N m)]: the wrench the operator
  /// applies to the handle, measured at the flange F, expressed in the haptic robot base H.
  Vector6d wrench_F_H = Vector6d::Zero();
  /// The robot's actual flange pose in its base (translation in m).
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  /// Bit set of kDeviceReady, kProtectiveStop, kSensorFault; other bits are reserved (0).
  std::uint32_t status = 0;
  /// Sequence of the last SetpointPacket of this session the device accepted (0 if none): lets
  /// the node measure the round-trip latency.
  std::uint64_t echo_sequence = 0;
};

/// Node -> device (type 2, kSetpointPacketSize bytes): one flange pose setpoint, plus the twin's
/// joint state for logging and display on the device side.
struct SetpointPacket {
  /// The session granted by the device's Welcome (non-zero).
  std::uint64_t session = 0;
  /// Sender's packet counter within the session: 1 for the first packet, +1 per packet sent.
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

/// Node -> device (type 3, kHelloPacketSize bytes, session 0): asks for a session. A new random
/// nonce per attempt; the Welcome must echo it.
struct HelloPacket {
  std::uint64_t sequence = 0;  ///< the node's Hello counter (from 1)
  Nonce node_nonce{};
};

/// Device -> node (type 4, kWelcomePacketSize bytes): grants the session in its header to the
/// node whose Hello carried node_nonce. The session id is the device's challenge: random, sent
/// only to that node, echoed in every Setpoint (docs/protocol.md, "What each nonce is for").
struct WelcomePacket {
  std::uint64_t session = 0;   ///< the new session (random, non-zero, chosen by the device)
  std::uint64_t sequence = 0;  ///< the device's counter of handshake replies (from 1)
  Nonce node_nonce{};          ///< echoed from the Hello
};

/// Why a device refused a datagram (RefusePacket::reason).
enum class RefuseReason : std::uint32_t {
  kNone = 0,            ///< (never sent)
  kBusy = 1,            ///< a Hello while the device is bound to another node
  kUnknownSession = 2,  ///< a Setpoint of a session the device does not know (session echoed)
  kVersion = 3,         ///< a datagram of another protocol version (e.g. a version 1 node)
  kTagRequired = 4,     ///< the device has a key and the datagram had no tag
  kTagUnexpected = 5,   ///< the device has no key and the datagram had a tag
};
/// The highest RefuseReason value; larger values are decoded as malformed.
inline constexpr std::uint32_t kMaxRefuseReason = 5;

/// Device -> node (type 5, kRefusePacketSize bytes): a refusal. Only kUnknownSession changes
/// the node's state, and only when session echoes the node's own session (a blind intruder
/// cannot guess it); the others are reported.
struct RefusePacket {
  /// kUnknownSession: the refused Setpoint's session; otherwise 0.
  std::uint64_t session = 0;
  std::uint64_t sequence = 0;  ///< the device's counter of handshake replies (from 1)
  RefuseReason reason = RefuseReason::kNone;
  /// A refused Hello's node_nonce, otherwise zeros.
  Nonce echo_nonce{};
};

/// Writes the packet into buf (little-endian, header included with flags 0, session and
/// sequence as given) and returns the number of bytes written: kSensorPacketSize, or 0 if
/// capacity is smaller. The rotation is sent as the unit quaternion (w >= 0) of X_HF.linear(),
/// which must be a rotation matrix.
std::size_t encode(const SensorPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;
/// As above for a SetpointPacket: returns kSetpointPacketSize, or 0 if capacity is smaller or
/// num_joints is outside [0, kMaxPacketJoints]. Joint entries >= num_joints are written as 0.
std::size_t encode(const SetpointPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;
/// Returns kHelloPacketSize (session 0), or 0 if capacity is smaller.
std::size_t encode(const HelloPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;
/// Returns kWelcomePacketSize, or 0 if capacity is smaller.
std::size_t encode(const WelcomePacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;
/// Returns kRefusePacketSize, or 0 if capacity is smaller.
std::size_t encode(const RefusePacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;

/// Why decode() rejected a datagram. The values up to kBadLimitValue are those of version 1.
enum class DecodeStatus : std::uint8_t {
  kOk,             ///< valid; the output was written
  kWrongSize,      ///< shorter than a header, or not the exact size of its type (+ tag if flagged)
  kBadMagic,       ///< the first four bytes are not "HTWN"
  kWrongVersion,   ///< a protocol version other than 1 and 2
  kWrongType,      ///< a valid header of another packet type
  kNotFinite,      ///< some f64 field is NaN or +-Inf
  kBadQuaternion,  ///< | |quat| - 1 | > kQuaternionNormTolerance
  kBadJointCount,  ///< num_joints > kMaxPacketJoints
  kBadLimitValue,  ///< a limit entry outside {-1, 0, +1}
  kVersion1,       ///< a protocol version 1 peer (kVersion1Message)
  kBadFlags,       ///< a reserved flag bit is set
  kBadSession,     ///< session 0 in a Sensor, Setpoint or Welcome, or non-zero in a Hello
  kZeroSequence,   ///< sequence 0 (never sent)
  kBadReason,      ///< a Refuse reason outside [1, kMaxRefuseReason]
};
/// Number of DecodeStatus values (an array indexed by DecodeStatus has this size).
inline constexpr std::size_t kNumDecodeStatuses =
    static_cast<std::size_t>(DecodeStatus::kBadReason) + 1;

/// What a version 1 peer is told (and what the node reports when it meets one).
inline constexpr const char* kVersion1Message =
    "protocol version 1 peer: this node speaks version 2 (docs/protocol.md#versioning)";

/// Allowed deviation of a decoded quaternion's norm from 1; within it, decode() normalises.
inline constexpr double kQuaternionNormTolerance = 1e-6;

/// A short lower-case description of the status ("ok", "wrong size", ...); never null.
const char* toString(DecodeStatus status) noexcept;
/// A short lower-case description of the reason ("busy", "unknown session", ...); never null.
const char* toString(RefuseReason reason) noexcept;

/// Checks the header of buf[0, len) and writes it into out: size >= header, magic, version
/// (kVersion1 for version 1), type known, reserved flag bits clear, and the length exact for the
/// type (with kTagSize more if kFlagTagged). Does not check session, sequence or the payload.
/// out is untouched unless the result is kOk.
DecodeStatus peekHeader(const std::uint8_t* buf, std::size_t len, PacketHeader& out) noexcept;

/// Checks the datagram buf[0, len) (tagged or not; the tag itself is not verified) and on
/// success writes it into out; out is untouched unless the result is kOk. Checks, in this order:
/// peekHeader(), type, session (non-zero; zero for Hello), sequence non-zero, then (Setpoint)
/// joint count and limit values, (Refuse) reason, then finiteness of every f64, then the
/// quaternion norm. The decoded rotation is that of the normalised quaternion.
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, SensorPacket& out) noexcept;
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, SetpointPacket& out) noexcept;
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, HelloPacket& out) noexcept;
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, WelcomePacket& out) noexcept;
DecodeStatus decode(const std::uint8_t* buf, std::size_t len, RefusePacket& out) noexcept;

/// The type announced by a valid header of buf[0, len) (peekHeader() kOk), else kUnknown.
PacketType peekType(const std::uint8_t* buf, std::size_t len) noexcept;

/// Decides which received packets of one sender and session to use: a packet is accepted only
/// if its sequence is greater than that of the last accepted one, so duplicates, replays and
/// packets overtaken by newer ones (reordered, late) are dropped. There is no restart rule: a
/// sender that restarts starts a new session, and the receiver reset()s its filter with it.
/// Sequence 0 is never sent and is always rejected.
class SequenceFilter {
 public:
  /// True if the packet with sequence seq should be used; updates the counters.
  bool accept(std::uint64_t seq) noexcept;

  /// Forgets the last accepted sequence and zeroes every counter (a new session).
  void reset() noexcept { *this = SequenceFilter(); }

  /// Sequence of the last accepted packet (0 before the first one).
  std::uint64_t getLastSequence() const noexcept { return last_; }
  std::uint64_t getNumAccepted() const noexcept { return num_accepted_; }
  /// Rejected packets whose sequence equals the last accepted one.
  std::uint64_t getNumDuplicates() const noexcept { return num_duplicates_; }
  /// Rejected packets whose sequence is below the last accepted one (reordered, late, replayed).
  std::uint64_t getNumStale() const noexcept { return num_stale_; }
  /// Rejected packets with sequence 0.
  std::uint64_t getNumInvalid() const noexcept { return num_invalid_; }
  /// Number of accepted packets that skipped at least one sequence number.
  std::uint64_t getNumGaps() const noexcept { return num_gaps_; }
  /// Sum of the skipped sequence numbers: packets presumably lost (never accepted; a packet that
  /// arrives after a newer one was accepted is counted here and in getNumStale()).
  std::uint64_t getNumLost() const noexcept { return num_lost_; }

 private:
  std::uint64_t last_ = 0;
  std::uint64_t num_accepted_ = 0;
  std::uint64_t num_duplicates_ = 0;
  std::uint64_t num_stale_ = 0;
  std::uint64_t num_invalid_ = 0;
  std::uint64_t num_gaps_ = 0;
  std::uint64_t num_lost_ = 0;
};

}  // namespace haptictwin
