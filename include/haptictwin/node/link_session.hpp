// The session rules of protocol v2 (docs/protocol.md, "Sessions"), for both ends of the link,
// independent of any socket and of the clock (time is passed in): UdpHapticDevice and
// haptictwin-device-sim use them, and a real bridge copies DeviceLinkSession.
//
//   node                                      device
//   Hello(node_nonce)               ------->  (unbound or the bound node: a pending session)
//                                   <-------  Welcome(session, node_nonce)
//   Setpoint(session, seq 1, 2, ...) ------>  binds the node endpoint at the first valid one
//                                   <-------  Sensor(session, seq 1, 2, ...), only to it
//
// The node accepts a Welcome only from the device endpoint echoing a recent Hello's nonce, then
// Sensor packets only from there with its session and a strictly increasing sequence. The device
// accepts Setpoints only from the bound endpoint and session, refuses another node's Hello
// (busy), answers a Setpoint of an unknown session with Refuse(unknown session) (rate limited),
// and ends the binding after session_timeout_s without a valid Setpoint. With a key
// (PacketAuthenticator) every datagram must carry a valid tag, and untagged ones are rejected;
// without one, tagged ones are (a key on one side only is refused, with a reason saying so).
//
// After construction nothing here allocates, blocks or throws, the handshake's random draws
// included (fillRandom: the kernel's getrandom, not libcrypto's reseeding generator).
// receive(), encode*(), makeHello() and update() are called in the real-time cycle, once per
// datagram or cycle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "haptictwin/node/nonce_ring.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/udp_socket.hpp"

namespace haptictwin {

/// Why a session dropped a received datagram.
enum class LinkReject : std::uint8_t {
  kNone = 0,        ///< not rejected
  kMalformed,       ///< decode() failed: LinkResult::status, LinkRejectCounts::malformed_by_status
  kVersion1,        ///< a protocol version 1 peer (kVersion1Message)
  kForeignSource,   ///< not from the peer endpoint (the device's, or the bound node's)
  kWrongSession,    ///< a session other than the current one (another or an old session)
  kStale,           ///< sequence below the last accepted one of the session (late or replayed)
  kDuplicate,       ///< sequence equal to the last accepted one (duplicated or replayed)
  kBadTag,          ///< the tag does not verify: tampered, or another key
  kUntagged,        ///< no tag, but this side has a key: give the peer the same --key-file
  kUnexpectedTag,   ///< a tag, but this side has no key: give it the peer's --key-file
  kBadNonce,        ///< a Welcome that does not echo the current Hello's nonce (late, replayed)
  kUnexpectedType,  ///< a valid packet this side does not take now (e.g. a Welcome while bound)
  kReplayedHello,   ///< device: a Hello whose nonce it saw among its last kNumSeenHelloNonces
  kHandshakesFull,  ///< device: every pending Welcome is another node's, younger than protected
};
inline constexpr std::size_t kNumLinkRejects =
    static_cast<std::size_t>(LinkReject::kHandshakesFull) + 1;

/// A short lower-case description ("foreign source", "bad tag", ...); never null.
const char* toString(LinkReject reject) noexcept;

/// Rejected datagrams by reason.
struct LinkRejectCounts {
  std::array<std::uint64_t, kNumLinkRejects> by_reason{};  ///< indexed by LinkReject
  /// kMalformed datagrams by DecodeStatus (kVersion1 is counted under LinkReject::kVersion1).
  std::array<std::uint64_t, kNumDecodeStatuses> malformed_by_status{};

  std::uint64_t get(LinkReject reject) const noexcept {
    return by_reason[static_cast<std::size_t>(reject)];
  }
  /// Every rejected datagram.
  std::uint64_t total() const noexcept;
  /// Adds every counter of other (a session's, to a process's totals).
  LinkRejectCounts& operator+=(const LinkRejectCounts& other) noexcept;
};

/// Counters of one end of the link, over all its sessions.
struct LinkSessionStats {
  LinkRejectCounts rejects;
  std::uint64_t accepted = 0;          ///< Sensor (node) or Setpoint (device) packets used
  std::uint64_t lost = 0;              ///< sequence numbers skipped within sessions
  std::uint64_t sessions_started = 0;  ///< node: Welcomes taken; device: bindings made
  std::uint64_t sessions_ended = 0;    ///< node: by Refuse or reconnect(); device: by timeout
  std::uint64_t hellos = 0;  ///< node: sent; device: answered (a Welcome or busy Refuse written)
  /// device: Hellos taken but not answered (a busy Refuse the rate limit silenced, no random
  /// session id, no reply buffer); with hellos and rejects, every Hello is counted once.
  std::uint64_t hellos_unanswered = 0;
  std::uint64_t reconnects = 0;             ///< node: sessions update() ended (no sample taken)
  std::uint64_t refusals_rate_limited = 0;  ///< device: Refuse replies not sent (rate limit)
  /// node: refusals received; device: refusals sent. Indexed by RefuseReason.
  std::array<std::uint64_t, kMaxRefuseReason + 1> refusals{};

  /// Adds every counter of other (a session a restart forgot, to the process's totals).
  LinkSessionStats& operator+=(const LinkSessionStats& other) noexcept;
};

/// What receive() did with one datagram.
enum class LinkEvent : std::uint8_t {
  kRejected,        ///< dropped and counted: LinkResult::reject
  kAccepted,        ///< a Sensor (node) or Setpoint (device) of the session was written out
  kHandshake,       ///< device: a Hello was answered (Welcome or Refuse in the reply buffer)
  kSessionStarted,  ///< node: a Welcome bound a new session (getSessionId())
  kSessionEnded,    ///< node: a Refuse(unknown session) of its session ended it: connecting
  kRefused,         ///< node: a refusal that changes nothing (LinkResult::refusal), reported
};

struct LinkResult {
  LinkEvent event = LinkEvent::kRejected;
  LinkReject reject = LinkReject::kNone;       ///< kRejected: why
  DecodeStatus status = DecodeStatus::kOk;     ///< LinkReject::kMalformed: the decoder's verdict
  RefuseReason refusal = RefuseReason::kNone;  ///< the refusal received (node) or sent (device)
  /// Device: bytes of a reply datagram written into the caller's buffer, to be sent to the
  /// datagram's sender; 0 if none. May be non-zero with kRejected (a Refuse).
  std::size_t reply_size = 0;
  bool new_session = false;  ///< device: this accepted Setpoint bound its session
};

/// Upper bounds of the session timings (s): larger values are refused by the constructors
/// (they would only hide a dead peer; and they keep every time in ns far from overflow).
inline constexpr double kMaxHelloInterval_s = 60.0;
inline constexpr double kMaxSessionTimeout_s = 3600.0;
inline constexpr double kMaxRefuseInterval_s = 60.0;
inline constexpr double kMaxReconnectTimeout_s = 3600.0;

/// The default time between Hello attempts (s); also how long the device protects a pending
/// Welcome from being replaced by another node's (kPendingProtection_s).
inline constexpr double kDefaultHelloInterval_s = 0.05;

/// A Welcome may echo any of the node's last this many Hellos (a round trip longer than the Hello
/// interval, up to this many intervals, still connects: a VPN, Wi-Fi).
inline constexpr std::size_t kNumRecentHelloNonces = 4;

struct NodeLinkConfig {
  /// Time between Hello attempts while connecting (s), in (0, kMaxHelloInterval_s]: bounds the
  /// handshake rate.
  double hello_interval_s = kDefaultHelloInterval_s;
  /// While bound, no Sensor of the session accepted for this long (s), in
  /// (0, kMaxReconnectTimeout_s], and update() starts a new handshake: whether the session's
  /// datagrams keep arriving rejected (stale, duplicate: a bridge that reset its sequence) or
  /// nothing arrives. The node derives its own from its watchdog (NodeParameters::
  /// reconnect_timeout_s: kReconnectWatchdogs * 0.02 s, this default).
  double reconnect_timeout_s = 1.0;
};

/// The node's end: connects to one device endpoint, then takes only that device session's
/// Sensor packets. The PacketAuthenticator (nullptr: no key) must outlive the session.
class NodeLinkSession {
 public:
  /// Throws std::invalid_argument naming hello_interval_s and its value if it is out of range.
  NodeLinkSession(const UdpEndpoint& device, PacketAuthenticator* auth,
                  const NodeLinkConfig& config = {});

  bool isBound() const noexcept { return session_ != 0; }
  /// The current session (0 while connecting). A change means a new session with the device.
  std::uint64_t getSessionId() const noexcept { return session_; }
  const UdpEndpoint& getDevice() const noexcept { return device_; }

  /// While connecting, when hello_interval_s has passed since the last Hello (or none was sent):
  /// writes a new Hello with a fresh nonce into buf and returns its size (send it to the
  /// device). Otherwise, or if capacity is too small or randomness failed, returns 0. A Welcome
  /// echoing any of the last kNumRecentHelloNonces Hellos' nonces of this attempt binds.
  std::size_t makeHello(std::int64_t now_ns, std::uint8_t* buf, std::size_t capacity) noexcept;

  /// While bound: sets packet.session and packet.sequence (the next of this session), encodes
  /// and (with a key) seals it into buf, and returns its size; 0 while connecting or if capacity
  /// is too small (buf of kMaxPacketSize is always enough).
  std::size_t encodeSetpoint(SetpointPacket& packet, std::uint8_t* buf,
                             std::size_t capacity) noexcept;

  /// Handles one received datagram data[0, len) from `from` at now_ns (node's clock, ns). A
  /// Sensor of the session is written into sensor (kAccepted); sensor is untouched otherwise.
  LinkResult receive(const std::uint8_t* data, std::size_t len, const UdpEndpoint& from,
                     std::int64_t now_ns, SensorPacket& sensor) noexcept;

  /// Ends the current session (if any; counted) and connects again: the next makeHello() sends
  /// at once. For the node's own decision that the device is gone.
  void reconnect() noexcept;

  /// While bound: reconnect()s (counted in reconnects) when no Sensor of the session was
  /// accepted for reconnect_timeout_s before now_ns (since the Welcome, or the last one
  /// accepted). Call once per cycle after the receive() calls. True if it did.
  bool update(std::int64_t now_ns) noexcept;

  /// The last refusal received from the device since the last session started (kNone if none).
  RefuseReason getLastRefusal() const noexcept { return last_refusal_; }
  /// Version 1 datagrams from the device's endpoint since the last session started.
  std::uint64_t getVersion1SinceSessionStart() const noexcept {
    return stats_.rejects.get(LinkReject::kVersion1) - version1_at_session_start_;
  }
  const LinkSessionStats& getStats() const noexcept { return stats_; }

 private:
  void endSession() noexcept;

  UdpEndpoint device_;
  PacketAuthenticator* auth_;
  std::int64_t hello_interval_ns_;
  std::int64_t reconnect_timeout_ns_;
  std::int64_t last_accepted_ns_ = 0;  // the Welcome's, then the last Sensor accepted
  std::uint64_t session_ = 0;
  std::uint64_t next_sequence_ = 1;  // of this session's Setpoints
  std::uint64_t hello_sequence_ = 0;
  std::int64_t last_hello_ns_ = 0;
  // The nonces of this attempt's last Hellos, the only ones a Welcome may echo (none: no Hello
  // of this attempt sent yet). Emptied when a session starts or ends.
  NonceRing<kNumRecentHelloNonces> nonces_;
  SequenceFilter filter_;
  RefuseReason last_refusal_ = RefuseReason::kNone;
  std::uint64_t version1_at_session_start_ = 0;  // stats_'s kVersion1 count then
  LinkSessionStats stats_;
};

struct DeviceLinkConfig {
  /// The binding ends when no valid Setpoint arrived for this long (s), in
  /// (0, kMaxSessionTimeout_s]. A Welcome not followed by a Setpoint expires after the same time.
  double session_timeout_s = 0.5;
  /// Least time between two Refuse replies of the same reason (s), in [0, kMaxRefuseInterval_s]:
  /// a flood of bad datagrams gets few answers. Each RefuseReason has its own budget (at most one
  /// reply per reason per interval, so at most kMaxRefuseReason per interval in all): a flood of
  /// unknown-session setpoints never silences the "busy" a second node needs to hear.
  double refuse_interval_s = 0.01;
};

/// Welcomes outstanding at once (each for another node endpoint); when all are taken, the oldest
/// is replaced, unless it is younger than kPendingProtection_s: then the Hello goes unanswered
/// (LinkReject::kHandshakesFull).
inline constexpr std::size_t kMaxPendingSessions = 8;
/// A pending Welcome younger than this (s) is never replaced by another endpoint's: its node,
/// Hello-ing every kDefaultHelloInterval_s, has time to send its first Setpoint, whatever a
/// burst of other Hellos (replayed from many ports) does.
inline constexpr double kPendingProtection_s = kDefaultHelloInterval_s;
/// The device remembers this many last Hello nonces and drops a Hello that repeats one
/// (LinkReject::kReplayedHello): with a key, a captured Hello replayed from other ports cannot
/// take the pending Welcomes.
inline constexpr std::size_t kNumSeenHelloNonces = 256;

/// The device's end (the template for a real bridge): binds one node at a time. The
/// PacketAuthenticator (nullptr: no key) must outlive the session.
class DeviceLinkSession {
 public:
  /// Throws std::invalid_argument naming the setting and its value if one is out of range.
  explicit DeviceLinkSession(PacketAuthenticator* auth, const DeviceLinkConfig& config = {});

  bool isBound() const noexcept { return bound_; }
  /// The bound session (0 if unbound).
  std::uint64_t getSessionId() const noexcept { return bound_ ? session_ : 0; }
  /// The bound node's endpoint (meaningless unless isBound()): send Sensor packets only there.
  const UdpEndpoint& getNode() const noexcept { return node_; }

  /// Handles one received datagram data[0, len) from `from` at now_ns (device's clock, ns). A
  /// Setpoint of the bound (or a pending) session is written into setpoint (kAccepted);
  /// setpoint is untouched otherwise. A reply (Welcome, Refuse) is written into reply (at least
  /// kMaxPacketSize bytes; smaller: no reply) with LinkResult::reply_size; send it to `from`.
  LinkResult receive(const std::uint8_t* data, std::size_t len, const UdpEndpoint& from,
                     std::int64_t now_ns, SetpointPacket& setpoint, std::uint8_t* reply,
                     std::size_t reply_capacity) noexcept;

  /// Ends the binding if no valid Setpoint arrived for session_timeout_s before now_ns, and
  /// forgets expired Welcomes; call once per cycle (receive() calls it too). True if the binding
  /// ended now (counted).
  bool update(std::int64_t now_ns) noexcept;

  /// While bound: sets packet.session, packet.sequence (the next of this session) and
  /// packet.echo_sequence (the last Setpoint accepted), encodes and (with a key) seals it into
  /// buf, and returns its size; 0 if unbound or capacity is too small.
  std::size_t encodeSensor(SensorPacket& packet, std::uint8_t* buf, std::size_t capacity) noexcept;

  const LinkSessionStats& getStats() const noexcept { return stats_; }

 private:
  struct Pending {
    UdpEndpoint node;
    std::uint64_t session = 0;  // 0: free slot
    std::int64_t since_ns = 0;  // its node's latest Hello
  };
  // The slot a Hello from `from` at now_ns takes: its own, a free one, or the oldest if it is
  // older than kPendingProtection_s; null if none.
  Pending* pendingSlotFor(const UdpEndpoint& from, std::int64_t now_ns) noexcept;
  std::size_t refuse(RefuseReason reason, std::uint64_t session, const Nonce& echo,
                     std::int64_t now_ns, std::uint8_t* reply, std::size_t capacity) noexcept;
  // A Hello that is no replay: busy, a Welcome, or unanswered (kHandshake, reply_size 0), or
  // rejected kHandshakesFull. Counts nothing of the Hello itself (receive() does).
  LinkResult answerHello(const HelloPacket& hello, const UdpEndpoint& from, std::int64_t now_ns,
                         std::uint8_t* reply, std::size_t reply_capacity) noexcept;

  PacketAuthenticator* auth_;
  std::int64_t timeout_ns_;
  std::int64_t refuse_interval_ns_;
  bool bound_ = false;
  UdpEndpoint node_;
  std::uint64_t session_ = 0;
  std::uint64_t next_sequence_ = 1;  // of this session's Sensor packets
  std::uint64_t reply_sequence_ = 0;
  std::int64_t last_setpoint_ns_ = 0;
  // Per RefuseReason: when its last Refuse was sent (valid once refused_once_ is set).
  std::array<bool, kMaxRefuseReason + 1> refused_once_{};
  std::array<std::int64_t, kMaxRefuseReason + 1> last_refuse_ns_{};
  std::array<Pending, kMaxPendingSessions> pending_{};
  NonceRing<kNumSeenHelloNonces> seen_nonces_;  // with a key only (docs/protocol.md)
  SequenceFilter filter_;
  LinkSessionStats stats_;
};

}  // namespace haptictwin
