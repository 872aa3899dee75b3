#include "haptictwin/node/link_session.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace haptictwin {

namespace {

// A setting in s as ns, refused unless finite and in [lo, hi] (and > 0 unless allow_zero).
std::int64_t checkedDuration_ns(const char* name, double value_s, double max_s, bool allow_zero) {
  const bool ok =
      std::isfinite(value_s) && (allow_zero ? value_s >= 0.0 : value_s > 0.0) && value_s <= max_s;
  if (!ok) {
    throw std::invalid_argument(std::string(name) + " = " + std::to_string(value_s) +
                                " s: must be " + (allow_zero ? ">= 0" : "> 0") +
                                " and <= " + std::to_string(max_s) + " s");
  }
  return std::llround(value_s * 1e9);
}

// now - since (ns), 0 if the clock went backwards; never overflows.
std::uint64_t elapsed_ns(std::int64_t now_ns, std::int64_t since_ns) noexcept {
  return now_ns >= since_ns
             ? static_cast<std::uint64_t>(now_ns) - static_cast<std::uint64_t>(since_ns)
             : 0;
}

bool isTaggedHeader(const PacketHeader& header) noexcept {
  return (header.flags & kFlagTagged) != 0;
}

// A fresh session id: random and non-zero. False if the generator failed.
bool newSessionId(std::uint64_t& session) noexcept {
  for (int attempt = 0; attempt < 4; ++attempt) {
    std::uint8_t bytes[8];
    if (!fillRandom(bytes, sizeof bytes)) return false;
    std::memcpy(&session, bytes, sizeof session);
    if (session != 0) return true;
  }
  return false;
}

// Encodes packet into buf and, with a key, seals it; 0 if it does not fit.
template <class Packet>
std::size_t encodeSealed(const Packet& packet, PacketAuthenticator* auth, std::uint8_t* buf,
                         std::size_t capacity) noexcept {
  const std::size_t len = encode(packet, buf, capacity);
  if (len == 0 || auth == nullptr) return len;
  return auth->seal(buf, len, capacity);
}

// Counts a rejected datagram in stats and says so.
LinkResult rejected(LinkSessionStats& stats, LinkReject why,
                    DecodeStatus status = DecodeStatus::kOk) noexcept {
  ++stats.rejects.by_reason[static_cast<std::size_t>(why)];
  if (why == LinkReject::kMalformed) {
    ++stats.rejects.malformed_by_status[static_cast<std::size_t>(status)];
  }
  LinkResult result;
  result.reject = why;
  result.status = status;
  return result;
}

// What happened, with the refusal received if any.
LinkResult happened(LinkEvent event, RefuseReason refusal = RefuseReason::kNone) noexcept {
  LinkResult result;
  result.event = event;
  result.refusal = refusal;
  return result;
}

// Passes seq through the session's filter: kNone if accepted (lost packets counted in stats),
// else why not.
LinkReject acceptSequence(SequenceFilter& filter, std::uint64_t seq,
                          LinkSessionStats& stats) noexcept {
  const std::uint64_t duplicates = filter.getNumDuplicates();
  const std::uint64_t lost = filter.getNumLost();
  if (!filter.accept(seq)) {
    return filter.getNumDuplicates() != duplicates ? LinkReject::kDuplicate : LinkReject::kStale;
  }
  stats.lost += filter.getNumLost() - lost;
  return LinkReject::kNone;
}

}  // namespace

const char* toString(LinkReject reject) noexcept {
  switch (reject) {
    case LinkReject::kNone:
      return "none";
    case LinkReject::kMalformed:
      return "malformed";
    case LinkReject::kVersion1:
      return "protocol version 1 peer";
    case LinkReject::kForeignSource:
      return "foreign source";
    case LinkReject::kWrongSession:
      return "wrong session";
    case LinkReject::kStale:
      return "stale";
    case LinkReject::kDuplicate:
      return "duplicate";
    case LinkReject::kBadTag:
      return "bad tag";
    case LinkReject::kUntagged:
      return "no tag but this side has a key";
    case LinkReject::kUnexpectedTag:
      return "a tag but this side has no key";
    case LinkReject::kBadNonce:
      return "welcome for another hello";
    case LinkReject::kUnexpectedType:
      return "unexpected packet type";
    case LinkReject::kReplayedHello:
      return "replayed hello";
    case LinkReject::kHandshakesFull:
      return "handshakes full";
  }
  return "unknown link reject";
}

std::uint64_t LinkRejectCounts::total() const noexcept {
  std::uint64_t sum = 0;
  for (std::size_t k = 1; k < kNumLinkRejects; ++k) sum += by_reason[k];
  return sum;
}

namespace {
template <typename T, std::size_t N>
void addEach(std::array<T, N>& sum, const std::array<T, N>& other) noexcept {
  for (std::size_t k = 0; k < N; ++k) sum[k] += other[k];
}
}  // namespace

LinkRejectCounts& LinkRejectCounts::operator+=(const LinkRejectCounts& other) noexcept {
  static_assert(sizeof(LinkRejectCounts) == sizeof(by_reason) + sizeof(malformed_by_status),
                "a new counter: add it here");
  addEach(by_reason, other.by_reason);
  addEach(malformed_by_status, other.malformed_by_status);
  return *this;
}

LinkSessionStats& LinkSessionStats::operator+=(const LinkSessionStats& other) noexcept {
  static_assert(
      sizeof(LinkSessionStats) == sizeof(rejects) + 8 * sizeof(std::uint64_t) + sizeof(refusals),
      "a new counter: add it here");
  rejects += other.rejects;
  accepted += other.accepted;
  lost += other.lost;
  sessions_started += other.sessions_started;
  sessions_ended += other.sessions_ended;
  hellos += other.hellos;
  hellos_unanswered += other.hellos_unanswered;
  reconnects += other.reconnects;
  refusals_rate_limited += other.refusals_rate_limited;
  addEach(refusals, other.refusals);
  return *this;
}

// ---------------------------------------------------------------------------------------------

NodeLinkSession::NodeLinkSession(const UdpEndpoint& device, PacketAuthenticator* auth,
                                 const NodeLinkConfig& config)
    : device_(device),
      auth_(auth),
      hello_interval_ns_(checkedDuration_ns("hello_interval_s", config.hello_interval_s,
                                            kMaxHelloInterval_s, false)),
      reconnect_timeout_ns_(checkedDuration_ns("reconnect_timeout_s", config.reconnect_timeout_s,
                                               kMaxReconnectTimeout_s, false)) {}

void NodeLinkSession::endSession() noexcept {
  if (session_ != 0) ++stats_.sessions_ended;
  session_ = 0;
  next_sequence_ = 1;
  filter_.reset();
  nonces_
      .clear();  // the next makeHello() sends at once, and no Welcome of an earlier attempt binds
}

void NodeLinkSession::reconnect() noexcept {
  endSession();
}

bool NodeLinkSession::update(std::int64_t now_ns) noexcept {
  // Rejected datagrams of the session (stale, duplicate) do not count as a live device: a bridge
  // that reset its sequence keeps sending them, and only a new session recovers it.
  if (!isBound() ||
      elapsed_ns(now_ns, last_accepted_ns_) <= static_cast<std::uint64_t>(reconnect_timeout_ns_)) {
    return false;
  }
  ++stats_.reconnects;
  reconnect();
  return true;
}

std::size_t NodeLinkSession::makeHello(std::int64_t now_ns, std::uint8_t* buf,
                                       std::size_t capacity) noexcept {
  if (isBound()) return 0;
  if (!nonces_.empty() &&
      elapsed_ns(now_ns, last_hello_ns_) < static_cast<std::uint64_t>(hello_interval_ns_)) {
    return 0;
  }
  const std::size_t needed = kHelloPacketSize + (auth_ != nullptr ? kTagSize : 0);
  if (buf == nullptr || capacity < needed) return 0;
  Nonce nonce;
  if (!fillRandom(nonce.data(), nonce.size())) return 0;
  HelloPacket hello;
  hello.sequence = ++hello_sequence_;
  hello.node_nonce = nonce;
  const std::size_t len = encodeSealed(hello, auth_, buf, capacity);
  if (len == 0) return 0;
  nonces_.push(nonce);
  last_hello_ns_ = now_ns;
  ++stats_.hellos;
  return len;
}

std::size_t NodeLinkSession::encodeSetpoint(SetpointPacket& packet, std::uint8_t* buf,
                                            std::size_t capacity) noexcept {
  if (!isBound()) return 0;
  packet.session = session_;
  packet.sequence = next_sequence_;
  const std::size_t len = encodeSealed(packet, auth_, buf, capacity);
  if (len > 0) ++next_sequence_;
  return len;
}

LinkResult NodeLinkSession::receive(const std::uint8_t* data, std::size_t len,
                                    const UdpEndpoint& from, std::int64_t now_ns,
                                    SensorPacket& sensor) noexcept {
  if (from != device_) return rejected(stats_, LinkReject::kForeignSource);
  PacketHeader header;
  const DecodeStatus status = peekHeader(data, len, header);
  if (status == DecodeStatus::kVersion1) return rejected(stats_, LinkReject::kVersion1, status);
  if (status != DecodeStatus::kOk) return rejected(stats_, LinkReject::kMalformed, status);

  // A refusal other than "unknown session" changes nothing: it is taken (reported) whatever its
  // tag, so that a node with a key on one side only learns why it cannot connect.
  RefusePacket refusal;
  if (header.type == PacketType::kRefuse) {
    const DecodeStatus refuse_status = decode(data, len, refusal);
    if (refuse_status != DecodeStatus::kOk) {
      return rejected(stats_, LinkReject::kMalformed, refuse_status);
    }
    if (refusal.reason != RefuseReason::kUnknownSession) {
      ++stats_.refusals[static_cast<std::size_t>(refusal.reason)];
      last_refusal_ = refusal.reason;
      return happened(LinkEvent::kRefused, refusal.reason);
    }
  }

  const bool tagged = isTaggedHeader(header);
  if (auth_ != nullptr) {
    if (!tagged) return rejected(stats_, LinkReject::kUntagged);
    if (!auth_->verify(data, len)) return rejected(stats_, LinkReject::kBadTag);
  } else if (tagged) {
    return rejected(stats_, LinkReject::kUnexpectedTag);
  }

  switch (header.type) {
    case PacketType::kSensor: {
      SensorPacket decoded;
      const DecodeStatus sensor_status = decode(data, len, decoded);
      if (sensor_status != DecodeStatus::kOk) {
        return rejected(stats_, LinkReject::kMalformed, sensor_status);
      }
      if (!isBound() || decoded.session != session_) {
        return rejected(stats_, LinkReject::kWrongSession);
      }
      const LinkReject order = acceptSequence(filter_, decoded.sequence, stats_);
      if (order != LinkReject::kNone) return rejected(stats_, order);
      ++stats_.accepted;
      last_accepted_ns_ = now_ns;
      sensor = decoded;
      return happened(LinkEvent::kAccepted);
    }
    case PacketType::kWelcome: {
      WelcomePacket welcome;
      const DecodeStatus welcome_status = decode(data, len, welcome);
      if (welcome_status != DecodeStatus::kOk) {
        return rejected(stats_, LinkReject::kMalformed, welcome_status);
      }
      if (isBound()) return rejected(stats_, LinkReject::kUnexpectedType);
      // One of this attempt's last Hellos (a slow round trip).
      if (!nonces_.contains(welcome.node_nonce)) return rejected(stats_, LinkReject::kBadNonce);
      session_ = welcome.session;
      last_accepted_ns_ = now_ns;  // the reconnect timeout runs from here
      next_sequence_ = 1;
      filter_.reset();
      nonces_.clear();  // the other Welcomes of this attempt are late now
      // What went wrong before this session is not why a later one fails.
      last_refusal_ = RefuseReason::kNone;
      version1_at_session_start_ = stats_.rejects.get(LinkReject::kVersion1);
      ++stats_.sessions_started;
      return happened(LinkEvent::kSessionStarted);
    }
    case PacketType::kRefuse: {  // unknown session (the others were taken above)
      ++stats_.refusals[static_cast<std::size_t>(refusal.reason)];
      last_refusal_ = refusal.reason;
      if (!isBound() || refusal.session != session_) {
        return rejected(stats_, LinkReject::kWrongSession);
      }
      endSession();
      return happened(LinkEvent::kSessionEnded, refusal.reason);
    }
    case PacketType::kSetpoint:
    case PacketType::kHello:
    case PacketType::kUnknown:
      break;
  }
  return rejected(stats_, LinkReject::kUnexpectedType);
}

// ---------------------------------------------------------------------------------------------

DeviceLinkSession::DeviceLinkSession(PacketAuthenticator* auth, const DeviceLinkConfig& config)
    : auth_(auth),
      timeout_ns_(checkedDuration_ns("session_timeout_s", config.session_timeout_s,
                                     kMaxSessionTimeout_s, false)),
      refuse_interval_ns_(checkedDuration_ns("refuse_interval_s", config.refuse_interval_s,
                                             kMaxRefuseInterval_s, true)) {}

std::size_t DeviceLinkSession::refuse(RefuseReason reason, std::uint64_t session, const Nonce& echo,
                                      std::int64_t now_ns, std::uint8_t* reply,
                                      std::size_t capacity) noexcept {
  // Each reason spends its own budget (a RefuseReason is in [1, kMaxRefuseReason] here).
  const auto k = static_cast<std::size_t>(reason);
  if (refused_once_[k] &&
      elapsed_ns(now_ns, last_refuse_ns_[k]) < static_cast<std::uint64_t>(refuse_interval_ns_)) {
    ++stats_.refusals_rate_limited;
    return 0;
  }
  if (reply == nullptr || capacity < kMaxPacketSize) return 0;
  RefusePacket refusal;
  refusal.session = session;
  refusal.sequence = ++reply_sequence_;
  refusal.reason = reason;
  refusal.echo_nonce = echo;
  const std::size_t len = encodeSealed(refusal, auth_, reply, capacity);
  if (len == 0) return 0;
  refused_once_[k] = true;
  last_refuse_ns_[k] = now_ns;
  ++stats_.refusals[static_cast<std::size_t>(reason)];
  return len;
}

DeviceLinkSession::Pending* DeviceLinkSession::pendingSlotFor(const UdpEndpoint& from,
                                                              std::int64_t now_ns) noexcept {
  for (Pending& p : pending_) {
    if (p.session != 0 && p.node == from) return &p;
  }
  for (Pending& p : pending_) {
    if (p.session == 0) return &p;
  }
  Pending* oldest = &pending_[0];
  for (Pending& p : pending_) {
    if (p.since_ns < oldest->since_ns) oldest = &p;
  }
  static constexpr auto kProtected_ns = static_cast<std::uint64_t>(kPendingProtection_s * 1e9);
  return elapsed_ns(now_ns, oldest->since_ns) >= kProtected_ns ? oldest : nullptr;
}

LinkResult DeviceLinkSession::answerHello(const HelloPacket& hello, const UdpEndpoint& from,
                                          std::int64_t now_ns, std::uint8_t* reply,
                                          std::size_t reply_capacity) noexcept {
  LinkResult result = happened(LinkEvent::kHandshake);
  if (bound_ && from != node_) {
    result.reply_size =
        refuse(RefuseReason::kBusy, 0, hello.node_nonce, now_ns, reply, reply_capacity);
    // Not when the rate limit silenced it.
    if (result.reply_size > 0) result.refusal = RefuseReason::kBusy;
    return result;
  }
  if (reply == nullptr || reply_capacity < kMaxPacketSize) return result;
  // One pending Welcome per node endpoint: its own slot, else a free one, else the oldest
  // unless it is still protected.
  Pending* slot = pendingSlotFor(from, now_ns);
  if (slot == nullptr) return rejected(stats_, LinkReject::kHandshakesFull);
  WelcomePacket welcome;
  // A node's repeated Hello (its round trip exceeds its Hello interval) gets the session it
  // was already offered: whichever Welcome it takes, its first Setpoint binds.
  const bool repeated = slot->session != 0 && slot->node == from;
  if (repeated) {
    welcome.session = slot->session;
  } else if (!newSessionId(welcome.session)) {
    return result;  // no randomness, no session
  }
  welcome.sequence = ++reply_sequence_;
  welcome.node_nonce = hello.node_nonce;
  result.reply_size = encodeSealed(welcome, auth_, reply, reply_capacity);
  if (result.reply_size > 0) {
    slot->node = from;
    slot->session = welcome.session;
    slot->since_ns = now_ns;
  }
  return result;
}

LinkResult DeviceLinkSession::receive(const std::uint8_t* data, std::size_t len,
                                      const UdpEndpoint& from, std::int64_t now_ns,
                                      SetpointPacket& setpoint, std::uint8_t* reply,
                                      std::size_t reply_capacity) noexcept {
  update(now_ns);  // a late loop must not let a setpoint revive an expired binding
  const Nonce no_nonce{};
  PacketHeader header;
  const DecodeStatus status = peekHeader(data, len, header);
  if (status == DecodeStatus::kVersion1) {
    LinkResult result = rejected(stats_, LinkReject::kVersion1, status);
    result.reply_size = refuse(RefuseReason::kVersion, 0, no_nonce, now_ns, reply, reply_capacity);
    if (result.reply_size > 0) result.refusal = RefuseReason::kVersion;
    return result;
  }
  if (status != DecodeStatus::kOk) return rejected(stats_, LinkReject::kMalformed, status);

  const bool tagged = isTaggedHeader(header);
  const bool key_mismatch = auth_ != nullptr ? !tagged : tagged;
  if (key_mismatch) {
    LinkResult result =
        rejected(stats_, auth_ != nullptr ? LinkReject::kUntagged : LinkReject::kUnexpectedTag);
    HelloPacket hello;
    if (header.type == PacketType::kHello && decode(data, len, hello) == DecodeStatus::kOk) {
      // Say why the handshake cannot succeed (a key on one side only).
      const RefuseReason why =
          auth_ != nullptr ? RefuseReason::kTagRequired : RefuseReason::kTagUnexpected;
      result.reply_size = refuse(why, 0, hello.node_nonce, now_ns, reply, reply_capacity);
      if (result.reply_size > 0) result.refusal = why;
    }
    return result;
  }
  if (auth_ != nullptr && !auth_->verify(data, len)) return rejected(stats_, LinkReject::kBadTag);

  switch (header.type) {
    case PacketType::kHello: {
      HelloPacket hello;
      const DecodeStatus hello_status = decode(data, len, hello);
      if (hello_status != DecodeStatus::kOk) {
        return rejected(stats_, LinkReject::kMalformed, hello_status);
      }
      // With a key, a nonce seen before is a replay (a node draws a new one for every Hello):
      // dropped before it can take a pending Welcome or cost a reply. Without one the scan
      // protects nothing (an intruder draws fresh nonces) and is skipped.
      if (auth_ != nullptr) {
        if (seen_nonces_.contains(hello.node_nonce)) {
          return rejected(stats_, LinkReject::kReplayedHello);
        }
        seen_nonces_.push(hello.node_nonce);
      }
      LinkResult result = answerHello(hello, from, now_ns, reply, reply_capacity);
      if (result.event == LinkEvent::kHandshake) {
        ++(result.reply_size > 0 ? stats_.hellos : stats_.hellos_unanswered);
      }
      return result;
    }
    case PacketType::kSetpoint: {
      SetpointPacket decoded;
      const DecodeStatus setpoint_status = decode(data, len, decoded);
      if (setpoint_status != DecodeStatus::kOk) {
        return rejected(stats_, LinkReject::kMalformed, setpoint_status);
      }
      LinkResult result;
      if (bound_ && decoded.session == session_) {
        if (from != node_) return rejected(stats_, LinkReject::kForeignSource);
        const LinkReject order = acceptSequence(filter_, decoded.sequence, stats_);
        if (order != LinkReject::kNone) return rejected(stats_, order);
      } else {
        Pending* slot = nullptr;
        for (Pending& p : pending_) {
          // Expired ones were freed by update(now_ns) above.
          if (p.session != 0 && p.session == decoded.session) slot = &p;
        }
        if (slot == nullptr) {
          result = rejected(stats_, LinkReject::kWrongSession);
          result.reply_size = refuse(RefuseReason::kUnknownSession, decoded.session, no_nonce,
                                     now_ns, reply, reply_capacity);
          if (result.reply_size > 0) result.refusal = RefuseReason::kUnknownSession;
          return result;
        }
        if (from != slot->node) return rejected(stats_, LinkReject::kForeignSource);
        // The first valid Setpoint of a Welcomed session binds its node (ending a previous
        // session of the same node); every other outstanding Welcome is void.
        if (bound_) ++stats_.sessions_ended;
        bound_ = true;
        node_ = from;
        session_ = decoded.session;
        next_sequence_ = 1;
        filter_.reset();
        acceptSequence(filter_, decoded.sequence, stats_);  // the first: always accepted
        pending_.fill(Pending{});
        ++stats_.sessions_started;
        result.new_session = true;
      }
      last_setpoint_ns_ = now_ns;
      ++stats_.accepted;
      setpoint = decoded;
      result.event = LinkEvent::kAccepted;
      return result;
    }
    case PacketType::kSensor:
    case PacketType::kWelcome:
    case PacketType::kRefuse:
    case PacketType::kUnknown:
      break;
  }
  return rejected(stats_, LinkReject::kUnexpectedType);
}

bool DeviceLinkSession::update(std::int64_t now_ns) noexcept {
  for (Pending& p : pending_) {
    if (p.session != 0 &&
        elapsed_ns(now_ns, p.since_ns) > static_cast<std::uint64_t>(timeout_ns_)) {
      p = Pending{};
    }
  }
  if (!bound_ || elapsed_ns(now_ns, last_setpoint_ns_) <= static_cast<std::uint64_t>(timeout_ns_)) {
    return false;
  }
  bound_ = false;
  ++stats_.sessions_ended;
  return true;
}

std::size_t DeviceLinkSession::encodeSensor(SensorPacket& packet, std::uint8_t* buf,
                                            std::size_t capacity) noexcept {
  if (!bound_) return 0;
  packet.session = session_;
  packet.sequence = next_sequence_;
  packet.echo_sequence = filter_.getLastSequence();
  const std::size_t len = encodeSealed(packet, auth_, buf, capacity);
  if (len > 0) ++next_sequence_;
  return len;
}

}  // namespace haptictwin
