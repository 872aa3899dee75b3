#include "haptictwin/node/protocol.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace haptictwin {

static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8,
              "the protocol's f64 is IEEE 754 binary64");

namespace {

// Byte offsets of version 2 (docs/protocol.md).
constexpr std::size_t kOffMagic = 0;
constexpr std::size_t kOffVersion = 4;
constexpr std::size_t kOffType = 6;
constexpr std::size_t kOffFlags = kHeaderFlagsOffset;
constexpr std::size_t kOffSession = 8;
constexpr std::size_t kOffSequence = 16;
static_assert(kOffSequence + 8 == kHeaderSize);

constexpr std::size_t kSensorOffTime = 24;
constexpr std::size_t kSensorOffWrench = 32;
constexpr std::size_t kSensorOffPosition = 80;
constexpr std::size_t kSensorOffQuaternion = 104;
constexpr std::size_t kSensorOffStatus = 136;
constexpr std::size_t kSensorOffReserved = 140;
constexpr std::size_t kSensorOffEcho = 144;
static_assert(kSensorOffEcho + 8 == kSensorPacketSize);

constexpr std::size_t kSetpointOffTime = 24;
constexpr std::size_t kSetpointOffPosition = 32;
constexpr std::size_t kSetpointOffQuaternion = 56;
constexpr std::size_t kSetpointOffState = 88;
constexpr std::size_t kSetpointOffNumJoints = 92;
constexpr std::size_t kSetpointOffQ = 96;
constexpr std::size_t kSetpointOffQd = kSetpointOffQ + 8 * kMaxPacketJoints;
constexpr std::size_t kSetpointOffLimit = kSetpointOffQd + 8 * kMaxPacketJoints;
static_assert(kSetpointOffLimit + kMaxPacketJoints == kSetpointPacketSize);

constexpr std::size_t kHelloOffNonce = 24;
static_assert(kHelloOffNonce + kNonceSize == kHelloPacketSize);

constexpr std::size_t kWelcomeOffNodeNonce = 24;
static_assert(kWelcomeOffNodeNonce + kNonceSize == kWelcomePacketSize);

constexpr std::size_t kRefuseOffReason = 24;
constexpr std::size_t kRefuseOffReserved = 28;
constexpr std::size_t kRefuseOffNonce = 32;
static_assert(kRefuseOffNonce + kNonceSize == kRefusePacketSize);

// Magic and version: the least a datagram must have to be told apart from a version 1 one.
constexpr std::size_t kVersionEnd = kOffVersion + 2;

// Little-endian stores and loads, byte by byte: correct on any host byte order.
void putU16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

void putU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}

void putU64(std::uint8_t* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}

void putI64(std::uint8_t* p, std::int64_t v) noexcept {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  putU64(p, u);
}

void putF64(std::uint8_t* p, double v) noexcept {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);  // the host's double and uint64 share their byte order
  putU64(p, u);
}

std::uint16_t getU16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

std::uint32_t getU32(const std::uint8_t* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

std::uint64_t getU64(const std::uint8_t* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

std::int64_t getI64(const std::uint8_t* p) noexcept {
  const std::uint64_t u = getU64(p);
  std::int64_t v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

double getF64(const std::uint8_t* p) noexcept {
  const std::uint64_t u = getU64(p);
  double v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

void putHeader(std::uint8_t* p, PacketType type, std::uint64_t session,
               std::uint64_t sequence) noexcept {
  putU32(p + kOffMagic, kMagic);
  putU16(p + kOffVersion, kProtocolVersion);
  p[kOffType] = static_cast<std::uint8_t>(type);
  p[kOffFlags] = 0;
  putU64(p + kOffSession, session);
  putU64(p + kOffSequence, sequence);
}

// Writes p (3 x f64) at off and the rotation's unit quaternion w, x, y, z (4 x f64, w >= 0)
// right after it at quat_off.
void putPose(std::uint8_t* buf, std::size_t off, std::size_t quat_off,
             const Eigen::Isometry3d& X) noexcept {
  for (int i = 0; i < 3; ++i) putF64(buf + off + 8 * i, X.translation()[i]);
  Eigen::Quaterniond quat(X.linear());
  const double norm = quat.norm();
  if (norm > 0.0 && std::isfinite(norm)) quat.coeffs() /= norm;
  if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();
  putF64(buf + quat_off, quat.w());
  putF64(buf + quat_off + 8, quat.x());
  putF64(buf + quat_off + 16, quat.y());
  putF64(buf + quat_off + 24, quat.z());
}

void putNonce(std::uint8_t* p, const Nonce& nonce) noexcept {
  std::memcpy(p, nonce.data(), kNonceSize);
}

void getNonce(const std::uint8_t* p, Nonce& nonce) noexcept {
  std::memcpy(nonce.data(), p, kNonceSize);
}

// The size of a packet of the given type without its tag; 0 for a type of no packet.
std::size_t packetSize(std::uint8_t type) noexcept {
  switch (static_cast<PacketType>(type)) {
    case PacketType::kSensor:
      return kSensorPacketSize;
    case PacketType::kSetpoint:
      return kSetpointPacketSize;
    case PacketType::kHello:
      return kHelloPacketSize;
    case PacketType::kWelcome:
      return kWelcomePacketSize;
    case PacketType::kRefuse:
      return kRefusePacketSize;
    case PacketType::kUnknown:
      break;
  }
  return 0;
}

// Checks the header of a datagram that should be of the given type, then its session (zero
// only in Hello; any in Refuse) and sequence.
DecodeStatus checkHeader(const std::uint8_t* buf, std::size_t len, PacketType type,
                         PacketHeader& header) noexcept {
  const DecodeStatus status = peekHeader(buf, len, header);
  if (status != DecodeStatus::kOk) return status;
  if (header.type != type) return DecodeStatus::kWrongType;
  if (type == PacketType::kHello ? header.session != 0
                                 : (header.session == 0 && type != PacketType::kRefuse)) {
    return DecodeStatus::kBadSession;
  }
  if (header.sequence == 0) return DecodeStatus::kZeroSequence;
  return DecodeStatus::kOk;
}

// True if the count f64 fields starting at off are all finite.
bool allFinite(const std::uint8_t* buf, std::size_t off, int count) noexcept {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(getF64(buf + off + 8 * static_cast<std::size_t>(i)))) return false;
  }
  return true;
}

// Reads the (finite) pose at off / quat_off; false if the quaternion is not of unit norm.
bool getPose(const std::uint8_t* buf, std::size_t off, std::size_t quat_off,
             Eigen::Isometry3d& X) noexcept {
  const Eigen::Quaterniond quat(getF64(buf + quat_off), getF64(buf + quat_off + 8),
                                getF64(buf + quat_off + 16), getF64(buf + quat_off + 24));
  const double norm = quat.norm();
  if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) return false;
  X.setIdentity();
  X.linear() = Eigen::Quaterniond(quat.coeffs() / norm).toRotationMatrix();
  for (int i = 0; i < 3; ++i) X.translation()[i] = getF64(buf + off + 8 * i);
  return true;
}

}  // namespace

std::size_t encode(const SensorPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept {
  if (buf == nullptr || capacity < kSensorPacketSize) return 0;
  putHeader(buf, PacketType::kSensor, packet.session, packet.sequence);
  putI64(buf + kSensorOffTime, packet.t_device_ns);
  for (int i = 0; i < 6; ++i) putF64(buf + kSensorOffWrench + 8 * i, packet.wrench_F_H[i]);
  putPose(buf, kSensorOffPosition, kSensorOffQuaternion, packet.X_HF);
  putU32(buf + kSensorOffStatus, packet.status);
  putU32(buf + kSensorOffReserved, 0);
  putU64(buf + kSensorOffEcho, packet.echo_sequence);
  return kSensorPacketSize;
}

std::size_t encode(const SetpointPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept {
  if (buf == nullptr || capacity < kSetpointPacketSize) return 0;
  if (packet.num_joints < 0 || packet.num_joints > kMaxPacketJoints) return 0;
  putHeader(buf, PacketType::kSetpoint, packet.session, packet.sequence);
  putI64(buf + kSetpointOffTime, packet.t_node_ns);
  putPose(buf, kSetpointOffPosition, kSetpointOffQuaternion, packet.X_HF_setpoint);
  putU32(buf + kSetpointOffState, packet.node_state);
  putU32(buf + kSetpointOffNumJoints, static_cast<std::uint32_t>(packet.num_joints));
  for (int i = 0; i < kMaxPacketJoints; ++i) {
    const bool used = i < packet.num_joints;
    const auto k = static_cast<std::size_t>(i);
    putF64(buf + kSetpointOffQ + 8 * k, used ? packet.q[k] : 0.0);
    putF64(buf + kSetpointOffQd + 8 * k, used ? packet.qd[k] : 0.0);
    const std::int8_t limit = used ? packet.limit[k] : std::int8_t{0};
    std::memcpy(buf + kSetpointOffLimit + k, &limit, 1);
  }
  return kSetpointPacketSize;
}

std::size_t encode(const HelloPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept {
  if (buf == nullptr || capacity < kHelloPacketSize) return 0;
  putHeader(buf, PacketType::kHello, 0, packet.sequence);
  putNonce(buf + kHelloOffNonce, packet.node_nonce);
  return kHelloPacketSize;
}

std::size_t encode(const WelcomePacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept {
  if (buf == nullptr || capacity < kWelcomePacketSize) return 0;
  putHeader(buf, PacketType::kWelcome, packet.session, packet.sequence);
  putNonce(buf + kWelcomeOffNodeNonce, packet.node_nonce);
  return kWelcomePacketSize;
}

std::size_t encode(const RefusePacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept {
  if (buf == nullptr || capacity < kRefusePacketSize) return 0;
  putHeader(buf, PacketType::kRefuse, packet.session, packet.sequence);
  putU32(buf + kRefuseOffReason, static_cast<std::uint32_t>(packet.reason));
  putU32(buf + kRefuseOffReserved, 0);
  putNonce(buf + kRefuseOffNonce, packet.echo_nonce);
  return kRefusePacketSize;
}

const char* toString(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kWrongSize:
      return "wrong size";
    case DecodeStatus::kBadMagic:
      return "bad magic";
    case DecodeStatus::kWrongVersion:
      return "wrong protocol version";
    case DecodeStatus::kWrongType:
      return "wrong packet type";
    case DecodeStatus::kNotFinite:
      return "non-finite value";
    case DecodeStatus::kBadQuaternion:
      return "quaternion not of unit norm";
    case DecodeStatus::kBadJointCount:
      return "too many joints";
    case DecodeStatus::kBadLimitValue:
      return "bad limit value";
    case DecodeStatus::kVersion1:
      return "protocol version 1 peer";
    case DecodeStatus::kBadFlags:
      return "reserved flag set";
    case DecodeStatus::kBadSession:
      return "bad session id";
    case DecodeStatus::kZeroSequence:
      return "sequence 0";
    case DecodeStatus::kBadReason:
      return "bad refuse reason";
  }
  return "unknown decode status";
}

const char* toString(RefuseReason reason) noexcept {
  switch (reason) {
    case RefuseReason::kNone:
      return "none";
    case RefuseReason::kBusy:
      return "busy: bound to another node";
    case RefuseReason::kUnknownSession:
      return "unknown session";
    case RefuseReason::kVersion:
      return "protocol version";
    case RefuseReason::kTagRequired:
      return "the device has a key and the datagram had no tag";
    case RefuseReason::kTagUnexpected:
      return "the device has no key and the datagram had a tag";
  }
  return "unknown refuse reason";
}

DecodeStatus peekHeader(const std::uint8_t* buf, std::size_t len, PacketHeader& out) noexcept {
  if (buf == nullptr || len < kVersionEnd) return DecodeStatus::kWrongSize;
  if (getU32(buf + kOffMagic) != kMagic) return DecodeStatus::kBadMagic;
  const std::uint16_t version = getU16(buf + kOffVersion);
  if (version == kProtocolVersion1) return DecodeStatus::kVersion1;
  if (version != kProtocolVersion) return DecodeStatus::kWrongVersion;
  if (len < kHeaderSize) return DecodeStatus::kWrongSize;
  const std::size_t size = packetSize(buf[kOffType]);
  if (size == 0) return DecodeStatus::kWrongType;
  const std::uint8_t flags = buf[kOffFlags];
  if ((flags & ~kFlagTagged) != 0) return DecodeStatus::kBadFlags;
  if (len != size + ((flags & kFlagTagged) != 0 ? kTagSize : 0)) return DecodeStatus::kWrongSize;
  out.type = static_cast<PacketType>(buf[kOffType]);
  out.flags = flags;
  out.session = getU64(buf + kOffSession);
  out.sequence = getU64(buf + kOffSequence);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const std::uint8_t* buf, std::size_t len, SensorPacket& out) noexcept {
  PacketHeader header;
  const DecodeStatus status = checkHeader(buf, len, PacketType::kSensor, header);
  if (status != DecodeStatus::kOk) return status;
  // wrench, position and quaternion are 13 consecutive f64.
  if (!allFinite(buf, kSensorOffWrench, 13)) return DecodeStatus::kNotFinite;
  Eigen::Isometry3d X_HF;
  if (!getPose(buf, kSensorOffPosition, kSensorOffQuaternion, X_HF)) {
    return DecodeStatus::kBadQuaternion;
  }
  out.session = header.session;
  out.sequence = header.sequence;
  out.t_device_ns = getI64(buf + kSensorOffTime);
  for (int i = 0; i < 6; ++i) out.wrench_F_H[i] = getF64(buf + kSensorOffWrench + 8 * i);
  out.X_HF = X_HF;
  out.status = getU32(buf + kSensorOffStatus);
  out.echo_sequence = getU64(buf + kSensorOffEcho);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const std::uint8_t* buf, std::size_t len, SetpointPacket& out) noexcept {
  PacketHeader header;
  const DecodeStatus status = checkHeader(buf, len, PacketType::kSetpoint, header);
  if (status != DecodeStatus::kOk) return status;
  const std::uint32_t num_joints = getU32(buf + kSetpointOffNumJoints);
  if (num_joints > static_cast<std::uint32_t>(kMaxPacketJoints)) {
    return DecodeStatus::kBadJointCount;
  }
  for (std::size_t k = 0; k < static_cast<std::size_t>(kMaxPacketJoints); ++k) {
    std::int8_t limit;
    std::memcpy(&limit, buf + kSetpointOffLimit + k, 1);
    if (limit < -1 || limit > 1) return DecodeStatus::kBadLimitValue;
  }
  // position, quaternion: 7 f64; q, qd: 2 * kMaxPacketJoints f64.
  if (!allFinite(buf, kSetpointOffPosition, 7) ||
      !allFinite(buf, kSetpointOffQ, 2 * kMaxPacketJoints)) {
    return DecodeStatus::kNotFinite;
  }
  Eigen::Isometry3d X_HF;
  if (!getPose(buf, kSetpointOffPosition, kSetpointOffQuaternion, X_HF)) {
    return DecodeStatus::kBadQuaternion;
  }
  out.session = header.session;
  out.sequence = header.sequence;
  out.t_node_ns = getI64(buf + kSetpointOffTime);
  out.X_HF_setpoint = X_HF;
  out.node_state = getU32(buf + kSetpointOffState);
  out.num_joints = static_cast<int>(num_joints);
  // Entries >= num_joints are 0 by the specification, whatever a sender put there: the decoded
  // packet is the one encode() sends (checked but not passed on, like the reserved fields).
  out.q.fill(0.0);
  out.qd.fill(0.0);
  out.limit.fill(0);
  for (std::size_t k = 0; k < num_joints; ++k) {
    out.q[k] = getF64(buf + kSetpointOffQ + 8 * k);
    out.qd[k] = getF64(buf + kSetpointOffQd + 8 * k);
    std::memcpy(&out.limit[k], buf + kSetpointOffLimit + k, 1);
  }
  return DecodeStatus::kOk;
}

DecodeStatus decode(const std::uint8_t* buf, std::size_t len, HelloPacket& out) noexcept {
  PacketHeader header;
  const DecodeStatus status = checkHeader(buf, len, PacketType::kHello, header);
  if (status != DecodeStatus::kOk) return status;
  out.sequence = header.sequence;
  getNonce(buf + kHelloOffNonce, out.node_nonce);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const std::uint8_t* buf, std::size_t len, WelcomePacket& out) noexcept {
  PacketHeader header;
  const DecodeStatus status = checkHeader(buf, len, PacketType::kWelcome, header);
  if (status != DecodeStatus::kOk) return status;
  out.session = header.session;
  out.sequence = header.sequence;
  getNonce(buf + kWelcomeOffNodeNonce, out.node_nonce);
  return DecodeStatus::kOk;
}

DecodeStatus decode(const std::uint8_t* buf, std::size_t len, RefusePacket& out) noexcept {
  PacketHeader header;
  const DecodeStatus status = checkHeader(buf, len, PacketType::kRefuse, header);
  if (status != DecodeStatus::kOk) return status;
  const std::uint32_t reason = getU32(buf + kRefuseOffReason);
  if (reason == 0 || reason > kMaxRefuseReason) return DecodeStatus::kBadReason;
  out.session = header.session;
  out.sequence = header.sequence;
  out.reason = static_cast<RefuseReason>(reason);
  getNonce(buf + kRefuseOffNonce, out.echo_nonce);
  return DecodeStatus::kOk;
}

PacketType peekType(const std::uint8_t* buf, std::size_t len) noexcept {
  PacketHeader header;
  return peekHeader(buf, len, header) == DecodeStatus::kOk ? header.type : PacketType::kUnknown;
}

bool SequenceFilter::accept(std::uint64_t seq) noexcept {
  if (seq == 0) {
    ++num_invalid_;
    return false;
  }
  if (seq == last_) {
    ++num_duplicates_;
    return false;
  }
  if (seq < last_) {
    ++num_stale_;
    return false;
  }
  // The first packet (last_ 0) may start anywhere: 1 .. seq-1 of the session were lost.
  if (seq > last_ + 1) {
    ++num_gaps_;
    num_lost_ += seq - last_ - 1;
  }
  last_ = seq;
  ++num_accepted_;
  return true;
}

}  // namespace haptictwin
