// libFuzzer target: protocol v2 on arbitrary datagrams. (1) The decoder, as every packet type:
// any DecodeStatus is a pass; a crash, UB, or an accepted packet that does not survive
// decode(encode(decoded)) is a finding: every field comes back bit for bit, except the rotation,
// which goes through a quaternion and back (kRotationTolerance). (2) The sessions: the datagram,
// as it is and sealed with the key, is delivered to a bound node and a bound device, with and
// without a key, from their peer and from a stranger. The fuzzer cannot know the random session
// id, the nonce or the key, so any datagram that a session accepts, or that starts or ends a
// session, is a finding.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "fuzz_support.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/protocol.hpp"
#include "protocol_fuzz_key.hpp"

namespace {

using haptictwin::DecodeStatus;
using haptictwin::fuzz::finding;
namespace ht = haptictwin;

// Largest element-wise difference allowed between a decoded rotation and the one decoded again
// after encode(): matrix -> quaternion -> matrix costs a few ulps per element in each conversion
// and in the normalisation, amplified at most 4x by the quaternion-to-matrix map (its partial
// derivatives are bounded by 2 |q| = 2 per term, two terms); 64 eps bounds that with margin.
constexpr double kRotationTolerance = 64 * std::numeric_limits<double>::epsilon();

using Buffer = std::array<std::uint8_t, ht::kMaxPacketSize>;

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void checkPose(const Eigen::Isometry3d& X, const Eigen::Isometry3d& again, const char* what) {
  const Eigen::Matrix3d R = X.linear();
  if (!X.matrix().allFinite()) finding(std::string(what) + ": decoded pose not finite");
  if (!((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <=
        kRotationTolerance)) {
    finding(std::string(what) + ": decoded rotation not orthonormal");
  }
  for (int i = 0; i < 3; ++i) {
    if (!sameBits(X.translation()[i], again.translation()[i])) {
      finding(std::string(what) + ": translation changed in decode(encode())");
    }
  }
  if (!((again.linear() - R).cwiseAbs().maxCoeff() <= kRotationTolerance)) {
    finding(std::string(what) + ": rotation changed in decode(encode()) beyond the tolerance");
  }
}

// Decodes data as Packet; if accepted, encodes it again (untagged) and decodes that: returns
// true with p and q filled for the field comparison. A valid header says whether it was tagged.
template <class Packet>
bool roundTrip(const std::uint8_t* data, std::size_t size, Packet& p, Packet& q, const char* what) {
  if (ht::decode(data, size, p) != DecodeStatus::kOk) return false;
  ht::PacketHeader header;
  if (ht::peekHeader(data, size, header) != DecodeStatus::kOk) {
    finding(std::string(what) + ": decoded, but its header is rejected");
  }
  const std::size_t untagged = size - ((header.flags & ht::kFlagTagged) != 0 ? ht::kTagSize : 0);
  Buffer buf{};
  const std::size_t n = ht::encode(p, buf.data(), buf.size());
  if (n != untagged) finding(std::string(what) + ": encode() gave another size");
  const DecodeStatus again = ht::decode(buf.data(), n, q);
  if (again != DecodeStatus::kOk) {
    finding(std::string(what) + ": re-encoded packet rejected: " + ht::toString(again));
  }
  return true;
}

void checkSensor(const std::uint8_t* data, std::size_t size) {
  ht::SensorPacket p, q;
  if (!roundTrip(data, size, p, q, "sensor")) return;
  bool same = p.session == q.session && p.sequence == q.sequence &&
              p.t_device_ns == q.t_device_ns && p.status == q.status &&
              p.echo_sequence == q.echo_sequence;
  for (int i = 0; i < 6; ++i) same = same && sameBits(p.wrench_F_H[i], q.wrench_F_H[i]);
  if (!same) finding("sensor: a field changed in decode(encode())");
  checkPose(p.X_HF, q.X_HF, "sensor");
}

void checkSetpoint(const std::uint8_t* data, std::size_t size) {
  ht::SetpointPacket p, q;
  if (!roundTrip(data, size, p, q, "setpoint")) return;
  if (p.num_joints < 0 || p.num_joints > ht::kMaxPacketJoints) {
    finding("setpoint: decoded num_joints out of range");
  }
  const bool same = p.session == q.session && p.sequence == q.sequence &&
                    p.t_node_ns == q.t_node_ns && p.node_state == q.node_state &&
                    p.num_joints == q.num_joints;
  if (!same) finding("setpoint: a header field changed in decode(encode())");
  for (std::size_t k = 0; k < p.q.size(); ++k) {
    if (!sameBits(p.q[k], q.q[k]) || !sameBits(p.qd[k], q.qd[k]) || p.limit[k] != q.limit[k]) {
      finding("setpoint: joint entry " + std::to_string(k) + " changed in decode(encode()) (" +
              std::to_string(p.num_joints) + " joints)");
    }
  }
  checkPose(p.X_HF_setpoint, q.X_HF_setpoint, "setpoint");
}

void checkHandshake(const std::uint8_t* data, std::size_t size) {
  ht::HelloPacket h, h2;
  if (roundTrip(data, size, h, h2, "hello") &&
      (h.sequence != h2.sequence || h.node_nonce != h2.node_nonce)) {
    finding("hello: a field changed in decode(encode())");
  }
  ht::WelcomePacket w, w2;
  if (roundTrip(data, size, w, w2, "welcome") &&
      (w.session != w2.session || w.sequence != w2.sequence || w.node_nonce != w2.node_nonce ||
       w.session == 0)) {
    finding("welcome: a field changed in decode(encode()), or session 0 accepted");
  }
  ht::RefusePacket r, r2;
  if (roundTrip(data, size, r, r2, "refuse") &&
      (r.session != r2.session || r.sequence != r2.sequence || r.reason != r2.reason ||
       r.echo_nonce != r2.echo_nonce || r.reason == ht::RefuseReason::kNone)) {
    finding("refuse: a field changed in decode(encode()), or reason 0 accepted");
  }
}

const ht::UdpEndpoint kNode{0x7F000001u, 40001};
const ht::UdpEndpoint kDevice{0x7F000001u, 50000};
const ht::UdpEndpoint kStranger{0x7F000001u, 40666};

ht::PacketAuthenticator& key() {
  static ht::PacketAuthenticator auth(
      ht::PresharedKey::fromHex(ht::fuzz::kProtocolFuzzKeyHex, "fuzz"));
  return auth;
}

// A node and a device bound to each other (a fresh random session per input).
struct BoundLink {
  explicit BoundLink(ht::PacketAuthenticator* auth) : node(kDevice, auth), device(auth) {
    Buffer buf{}, reply{};
    ht::SetpointPacket setpoint;
    ht::SensorPacket sensor;
    std::size_t n = node.makeHello(0, buf.data(), buf.size());
    const ht::LinkResult r =
        device.receive(buf.data(), n, kNode, 0, setpoint, reply.data(), reply.size());
    node.receive(reply.data(), r.reply_size, kDevice, 0, sensor);
    n = node.encodeSetpoint(setpoint, buf.data(), buf.size());
    device.receive(buf.data(), n, kNode, 0, setpoint, reply.data(), reply.size());
    if (!node.isBound() || !device.isBound()) finding("fuzz set-up: the handshake failed");
  }
  ht::NodeLinkSession node;
  ht::DeviceLinkSession device;
};

// Delivers data to both ends of a bound link from each endpoint; nothing may be accepted.
void checkSessions(const std::uint8_t* data, std::size_t size, ht::PacketAuthenticator* auth,
                   const char* what) {
  BoundLink link(auth);
  const std::uint64_t session = link.node.getSessionId();
  Buffer reply{};
  ht::SetpointPacket setpoint;
  ht::SensorPacket sensor;
  for (const ht::UdpEndpoint& from : {kNode, kStranger}) {
    const ht::LinkResult r =
        link.device.receive(data, size, from, 1, setpoint, reply.data(), reply.size());
    if (r.event == ht::LinkEvent::kAccepted || link.device.getNode() != kNode ||
        link.device.getSessionId() != session) {
      finding(std::string(what) + ": the device took a datagram the fuzzer cannot have made");
    }
    if (r.reply_size > reply.size()) finding(std::string(what) + ": reply larger than its buffer");
  }
  for (const ht::UdpEndpoint& from : {kDevice, kStranger}) {
    const ht::LinkResult r = link.node.receive(data, size, from, 1, sensor);
    if (r.event == ht::LinkEvent::kAccepted || r.event == ht::LinkEvent::kSessionStarted ||
        r.event == ht::LinkEvent::kSessionEnded || link.node.getSessionId() != session) {
      finding(std::string(what) + ": the node took a datagram the fuzzer cannot have made");
    }
  }
  const ht::LinkSessionStats& s = link.node.getStats();
  if (s.rejects.total() > 2 ||
      s.rejects.malformed_by_status[static_cast<std::size_t>(DecodeStatus::kOk)] != 0) {
    finding(std::string(what) + ": a datagram counted twice, or malformed as ok");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  checkSensor(data, size);
  checkSetpoint(data, size);
  checkHandshake(data, size);
  (void)ht::peekType(data, size);
  checkSessions(data, size, nullptr, "no key");
  checkSessions(data, size, &key(), "key");
  // The same bytes sealed with the key (flag set, tag appended): past the tag check, the
  // sessions' other checks must still hold.
  if (size >= ht::kHeaderSize && size + ht::kTagSize <= ht::kMaxPacketSize) {
    Buffer sealed{};
    std::memcpy(sealed.data(), data, size);
    const std::size_t n = key().seal(sealed.data(), size, sealed.size());
    if (n != size + ht::kTagSize) finding("seal() failed on a buffer with room");
    if (!key().verify(sealed.data(), n)) finding("verify() rejected a sealed datagram");
    checkSensor(sealed.data(), n);
    checkSetpoint(sealed.data(), n);
    checkHandshake(sealed.data(), n);
    checkSessions(sealed.data(), n, &key(), "sealed");
  }
  return 0;
}
