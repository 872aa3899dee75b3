// The session rules of protocol v2 (node/link_session.hpp), without sockets: the handshake, an
// intruder's Hello, setpoints and readings from foreign endpoints or other sessions, replays of
// captured datagrams, tampered and untagged datagrams with a key, a key on one side only, the
// device's session timeout, Refuse(unknown session), version 1 peers, and no allocation per
// datagram (not even inside libcrypto).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "crypto_allocations.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {

// Readable failures: names, not bytes (found by argument-dependent lookup, so not in the
// anonymous namespace).
void PrintTo(LinkReject r, std::ostream* os) {
  *os << toString(r);
}
void PrintTo(DecodeStatus s, std::ostream* os) {
  *os << toString(s);
}
void PrintTo(RefuseReason r, std::ostream* os) {
  *os << toString(r);
}
void PrintTo(LinkEvent e, std::ostream* os) {
  static const char* const kNames[] = {"rejected",        "accepted",      "handshake",
                                       "session started", "session ended", "refused"};
  const auto k = static_cast<std::size_t>(e);
  *os << (k < 6 ? kNames[k] : "?");
}

namespace {

const UdpEndpoint kNode{0x7F000001u, 40001};
const UdpEndpoint kOtherNode{0x7F000001u, 40002};
const UdpEndpoint kDevice{0x7F000001u, 50000};
const UdpEndpoint kIntruder{0x7F000001u, 40666};

constexpr std::int64_t kMs = 1'000'000;  // ns

using Datagram = std::vector<std::uint8_t>;

std::unique_ptr<PacketAuthenticator> makeAuth(char digit) {
  return std::make_unique<PacketAuthenticator>(PresharedKey::fromHex(std::string(64, digit), "t"));
}

// One node and one device session, their buffers and the datagrams between them.
struct Link {
  explicit Link(PacketAuthenticator* node_auth = nullptr,
                PacketAuthenticator* device_auth = nullptr, DeviceLinkConfig device_config = {})
      : node(kDevice, node_auth), device(device_auth, device_config) {}

  // The node's Hello at t (empty if none is due).
  Datagram hello(std::int64_t t) {
    const std::size_t n = node.makeHello(t, buf.data(), buf.size());
    return Datagram(buf.begin(), buf.begin() + static_cast<long>(n));
  }
  // Delivers d from `from` to the device at t; the reply (if any) is left in `reply`.
  LinkResult toDevice(const Datagram& d, std::int64_t t, const UdpEndpoint& from = kNode) {
    const LinkResult r =
        device.receive(d.data(), d.size(), from, t, setpoint, reply_buf.data(), reply_buf.size());
    reply.assign(reply_buf.begin(), reply_buf.begin() + static_cast<long>(r.reply_size));
    return r;
  }
  LinkResult toNode(const Datagram& d, std::int64_t t, const UdpEndpoint& from = kDevice) {
    return node.receive(d.data(), d.size(), from, t, sensor);
  }
  Datagram nodeSetpoint(double x) {
    SetpointPacket p;
    p.X_HF_setpoint.translation().x() = x;
    const std::size_t n = node.encodeSetpoint(p, buf.data(), buf.size());
    return Datagram(buf.begin(), buf.begin() + static_cast<long>(n));
  }
  Datagram deviceSensor(double fx) {
    SensorPacket p;
    p.wrench_F_H[0] = fx;
    p.status = SensorPacket::kDeviceReady;
    const std::size_t n = device.encodeSensor(p, buf.data(), buf.size());
    return Datagram(buf.begin(), buf.begin() + static_cast<long>(n));
  }
  // Hello, Welcome, first Setpoint: both ends bound.
  void connect(std::int64_t t) {
    const Datagram h = hello(t);
    ASSERT_FALSE(h.empty());
    ASSERT_EQ(toDevice(h, t).event, LinkEvent::kHandshake);
    ASSERT_FALSE(reply.empty());
    ASSERT_EQ(toNode(reply, t).event, LinkEvent::kSessionStarted);
    const LinkResult first = toDevice(nodeSetpoint(0.0), t);
    ASSERT_EQ(first.event, LinkEvent::kAccepted);
    ASSERT_TRUE(first.new_session);
    ASSERT_TRUE(device.isBound());
  }

  NodeLinkSession node;
  DeviceLinkSession device;
  std::array<std::uint8_t, kMaxPacketSize> buf{}, reply_buf{};
  Datagram reply;
  SetpointPacket setpoint;
  SensorPacket sensor;
};

RefusePacket decodeRefuse(const Datagram& d) {
  RefusePacket r;
  EXPECT_EQ(decode(d.data(), d.size(), r), DecodeStatus::kOk);
  return r;
}
WelcomePacket decodeWelcome(const Datagram& d) {
  WelcomePacket w;
  EXPECT_EQ(decode(d.data(), d.size(), w), DecodeStatus::kOk);
  return w;
}

TEST(LinkSession, HandshakeBindsOneSessionAndTheStreamsFlow) {
  Link link;
  EXPECT_FALSE(link.node.isBound());
  EXPECT_TRUE(link.nodeSetpoint(0.1).empty());  // no session, no setpoint
  EXPECT_TRUE(link.deviceSensor(1.0).empty());  // no node, no reading
  link.connect(0);
  EXPECT_NE(link.node.getSessionId(), 0u);
  EXPECT_EQ(link.node.getSessionId(), link.device.getSessionId());
  EXPECT_EQ(link.device.getNode(), kNode);
  EXPECT_EQ(link.setpoint.session, link.node.getSessionId());
  EXPECT_EQ(link.setpoint.sequence, 1u);

  for (int k = 1; k <= 5; ++k) {
    ASSERT_EQ(link.toDevice(link.nodeSetpoint(0.01 * k), k * kMs).event, LinkEvent::kAccepted);
    EXPECT_EQ(link.setpoint.X_HF_setpoint.translation().x(), 0.01 * k);
    const Datagram s = link.deviceSensor(k);
    ASSERT_EQ(s.size(), kSensorPacketSize);
    ASSERT_EQ(link.toNode(s, k * kMs).event, LinkEvent::kAccepted);
    EXPECT_EQ(link.sensor.wrench_F_H[0], k);
    EXPECT_EQ(link.sensor.sequence, static_cast<std::uint64_t>(k));
    EXPECT_EQ(link.sensor.echo_sequence, static_cast<std::uint64_t>(k + 1));  // setpoints 1..k+1
  }
  EXPECT_EQ(link.node.getStats().accepted, 5u);
  EXPECT_EQ(link.device.getStats().accepted, 6u);
  EXPECT_EQ(link.node.getStats().rejects.total(), 0u);
  EXPECT_EQ(link.device.getStats().rejects.total(), 0u);
  EXPECT_EQ(link.node.getStats().sessions_started, 1u);
  EXPECT_EQ(link.device.getStats().sessions_started, 1u);
}

TEST(LinkSession, HellosAreRateLimitedWithAFreshNonceEach) {
  Link link;
  const Datagram first = link.hello(0);
  ASSERT_EQ(first.size(), kHelloPacketSize);
  EXPECT_TRUE(link.hello(49 * kMs).empty());  // default interval 50 ms
  const Datagram second = link.hello(50 * kMs);
  ASSERT_EQ(second.size(), kHelloPacketSize);
  HelloPacket a, b;
  ASSERT_EQ(decode(first.data(), first.size(), a), DecodeStatus::kOk);
  ASSERT_EQ(decode(second.data(), second.size(), b), DecodeStatus::kOk);
  EXPECT_NE(a.node_nonce, b.node_nonce);
  EXPECT_EQ(b.sequence, a.sequence + 1);
  EXPECT_EQ(link.node.getStats().hellos, 2u);

  // The device answers both, with the same session (one pending Welcome per endpoint); the node
  // takes whichever comes first (a slow round trip), and no other once bound.
  ASSERT_EQ(link.toDevice(first, 60 * kMs).event, LinkEvent::kHandshake);
  const Datagram welcome_old = link.reply;
  ASSERT_EQ(link.toDevice(second, 60 * kMs).event, LinkEvent::kHandshake);
  const Datagram welcome_new = link.reply;
  WelcomePacket w_old, w_new;
  ASSERT_EQ(decode(welcome_old.data(), welcome_old.size(), w_old), DecodeStatus::kOk);
  ASSERT_EQ(decode(welcome_new.data(), welcome_new.size(), w_new), DecodeStatus::kOk);
  EXPECT_EQ(w_old.session, w_new.session);
  EXPECT_EQ(link.toNode(welcome_old, 61 * kMs).event, LinkEvent::kSessionStarted);
  // The other Welcome, or a replayed one, once bound is not taken.
  EXPECT_EQ(link.toNode(welcome_new, 61 * kMs).reject, LinkReject::kUnexpectedType);
  EXPECT_EQ(link.toNode(welcome_old, 62 * kMs).reject, LinkReject::kUnexpectedType);
  EXPECT_TRUE(link.hello(1000 * kMs).empty());  // bound: no Hello
}

// Review of issue 14: with a key, one captured Hello replayed from 8 source ports took every
// pending Welcome, the real node's included, and its first setpoint was refused as unknown
// session. The device drops a Hello whose nonce it has seen.
TEST(LinkSession, ACapturedHelloReplayedFromEightPortsLeavesTheRealNodesWelcome) {
  auto node_key = makeAuth('5'), device_key = makeAuth('5');
  Link link(node_key.get(), device_key.get());
  const Datagram hello = link.hello(0);  // captured by the attacker on its way
  ASSERT_EQ(link.toDevice(hello, 0).event, LinkEvent::kHandshake);
  const Datagram welcome = link.reply;
  static_assert(kMaxPendingSessions == 8, "one replay per pending slot");
  for (std::uint16_t k = 0; k < kMaxPendingSessions; ++k) {
    const UdpEndpoint port{kIntruder.address, static_cast<std::uint16_t>(41000 + k)};
    const LinkResult r = link.toDevice(hello, kMs, port);
    EXPECT_EQ(r.reject, LinkReject::kReplayedHello) << "replay " << k;
    EXPECT_EQ(r.reply_size, 0u) << "a replay is never answered";
  }
  ASSERT_EQ(link.toNode(welcome, 2 * kMs).event, LinkEvent::kSessionStarted);
  const LinkResult first = link.toDevice(link.nodeSetpoint(0.0), 2 * kMs);
  EXPECT_EQ(first.event, LinkEvent::kAccepted) << toString(first.reject);
  EXPECT_TRUE(first.new_session);
  EXPECT_TRUE(link.device.isBound());
  EXPECT_EQ(link.device.getNode(), kNode);
  EXPECT_EQ(link.device.getStats().rejects.get(LinkReject::kReplayedHello), kMaxPendingSessions);
}

// Hellos the device never saw (fresh ones without a key, or captures it missed) from many ports
// cannot push out a pending Welcome younger than kPendingProtection_s: the 8th finds the table
// full and goes unanswered; once the protection has passed, the oldest is replaced.
TEST(LinkSession, ABurstOfOtherHellosDoesNotReplaceAFreshPendingWelcome) {
  Link link;
  const Datagram hello = link.hello(0);
  ASSERT_EQ(link.toDevice(hello, 0).event, LinkEvent::kHandshake);
  const Datagram welcome = link.reply;
  auto otherHello = [](std::int64_t t) {
    NodeLinkSession other(kDevice, nullptr);
    std::array<std::uint8_t, kMaxPacketSize> b{};
    const std::size_t n = other.makeHello(t, b.data(), b.size());
    return Datagram(b.begin(), b.begin() + static_cast<long>(n));
  };
  const auto protection_ns = static_cast<std::int64_t>(kPendingProtection_s * 1e9);
  for (std::uint16_t k = 0; k < kMaxPendingSessions; ++k) {
    const UdpEndpoint port{kIntruder.address, static_cast<std::uint16_t>(41000 + k)};
    const LinkResult r = link.toDevice(otherHello(kMs), kMs, port);
    if (k + 1u < kMaxPendingSessions) {
      EXPECT_EQ(r.event, LinkEvent::kHandshake) << "a free slot for Hello " << k;
    } else {
      EXPECT_EQ(r.reject, LinkReject::kHandshakesFull) << "the node's slot is protected";
      EXPECT_EQ(r.reply_size, 0u);
    }
  }
  ASSERT_EQ(link.toNode(welcome, 2 * kMs).event, LinkEvent::kSessionStarted);
  const LinkResult first = link.toDevice(link.nodeSetpoint(0.0), 2 * kMs);
  EXPECT_EQ(first.event, LinkEvent::kAccepted) << toString(first.reject);
  EXPECT_EQ(link.device.getNode(), kNode);

  // Without a binding in between, the oldest slot is replaced once it is older than protected.
  Link late;
  ASSERT_EQ(late.toDevice(late.hello(0), 0).event, LinkEvent::kHandshake);
  for (std::uint16_t k = 0; k + 1u < kMaxPendingSessions; ++k) {
    const UdpEndpoint port{kIntruder.address, static_cast<std::uint16_t>(41000 + k)};
    ASSERT_EQ(late.toDevice(otherHello(kMs), kMs, port).event, LinkEvent::kHandshake);
  }
  const UdpEndpoint last{kIntruder.address, 42000};
  EXPECT_EQ(late.toDevice(otherHello(protection_ns - 1), protection_ns - 1, last).reject,
            LinkReject::kHandshakesFull);
  EXPECT_EQ(late.toDevice(otherHello(protection_ns), protection_ns, last).event,
            LinkEvent::kHandshake);
}

// Review of issue 14: a Welcome that came back later than the Hello interval echoed an earlier
// Hello's nonce and was rejected as "welcome for another hello", every time: the node never
// connected over a link with a round trip above 50 ms. It takes a Welcome echoing any of its
// last kNumRecentHelloNonces Hellos, and the device gives every Hello of one endpoint the same
// pending session, so whichever Welcome is taken, the first setpoint binds.
TEST(LinkSession, AWelcomeArriving120MsAfterItsHelloConnects) {
  Link link;
  constexpr std::int64_t kOneWay = 60 * kMs;  // a 120 ms round trip
  std::vector<Datagram> hellos;
  for (std::int64_t t = 0; t <= 100 * kMs; t += 50 * kMs) hellos.push_back(link.hello(t));
  ASSERT_EQ(hellos.size(), 3u);
  for (const Datagram& h : hellos) ASSERT_FALSE(h.empty());
  std::vector<Datagram> welcomes;
  for (std::size_t k = 0; k < hellos.size(); ++k) {
    ASSERT_EQ(link.toDevice(hellos[k], kOneWay + 50 * kMs * static_cast<std::int64_t>(k)).event,
              LinkEvent::kHandshake);
    welcomes.push_back(link.reply);
  }
  // The first Welcome reaches the node at 120 ms, after the third Hello.
  const LinkResult r = link.toNode(welcomes[0], 2 * kOneWay);
  ASSERT_EQ(r.event, LinkEvent::kSessionStarted) << toString(r.reject);
  // Its first setpoint reaches the device at 180 ms, after the third Hello's Welcome.
  const LinkResult first = link.toDevice(link.nodeSetpoint(0.0), 3 * kOneWay);
  EXPECT_EQ(first.event, LinkEvent::kAccepted) << toString(first.reject);
  EXPECT_TRUE(first.new_session);
  EXPECT_EQ(link.device.getSessionId(), link.node.getSessionId());
}

// The window is bounded: a Welcome to the Hello kNumRecentHelloNonces attempts back is late.
TEST(LinkSession, AWelcomeToAHelloOlderThanTheRecentOnesIsRejected) {
  Link link;
  Datagram oldest;
  for (std::size_t k = 0; k <= kNumRecentHelloNonces; ++k) {
    const Datagram h = link.hello(static_cast<std::int64_t>(k) * 50 * kMs);
    ASSERT_FALSE(h.empty());
    if (k == 0) oldest = h;
  }
  ASSERT_EQ(link.toDevice(oldest, 300 * kMs).event, LinkEvent::kHandshake);
  EXPECT_EQ(link.toNode(link.reply, 300 * kMs).reject, LinkReject::kBadNonce);
  EXPECT_FALSE(link.node.isBound());
}

TEST(LinkSession, AnIntrudersHelloWhileBoundIsRefusedBusy) {
  Link link;
  link.connect(0);
  const std::uint64_t session = link.node.getSessionId();
  NodeLinkSession intruder(kDevice, nullptr);
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = intruder.makeHello(0, buf.data(), buf.size());
  const Datagram hello(buf.begin(), buf.begin() + static_cast<long>(n));
  const LinkResult r = link.toDevice(hello, kMs, kIntruder);
  EXPECT_EQ(r.event, LinkEvent::kHandshake);
  EXPECT_EQ(r.refusal, RefuseReason::kBusy);
  const RefusePacket refusal = decodeRefuse(link.reply);
  EXPECT_EQ(refusal.reason, RefuseReason::kBusy);
  EXPECT_EQ(refusal.session, 0u);  // the bound session is never told to another node
  HelloPacket h;
  ASSERT_EQ(decode(hello.data(), hello.size(), h), DecodeStatus::kOk);
  EXPECT_EQ(refusal.echo_nonce, h.node_nonce);
  EXPECT_EQ(link.device.getStats().refusals[static_cast<std::size_t>(RefuseReason::kBusy)], 1u);

  // The intruder learns it is busy, and stays unbound; the bound session goes on.
  SensorPacket unused;
  const LinkResult told =
      intruder.receive(link.reply.data(), link.reply.size(), kDevice, kMs, unused);
  EXPECT_EQ(told.event, LinkEvent::kRefused);
  EXPECT_EQ(intruder.getLastRefusal(), RefuseReason::kBusy);
  EXPECT_FALSE(intruder.isBound());
  EXPECT_EQ(link.device.getSessionId(), session);
  EXPECT_EQ(link.device.getNode(), kNode);
  EXPECT_EQ(link.toDevice(link.nodeSetpoint(0.2), 2 * kMs).event, LinkEvent::kAccepted);
}

// The device's `hellos` counts Hellos answered: a busy Hello the rate limit silenced is neither
// counted nor reported as refused (both were, and the device-sim printed it as answered).
TEST(LinkSession, ABusyHelloTheRateLimitSilencedIsNeitherCountedNorRefused) {
  Link link;
  link.connect(0);
  const std::uint64_t hellos_bound = link.device.getStats().hellos;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  NodeLinkSession intruder(kDevice, nullptr);
  std::size_t n = intruder.makeHello(0, buf.data(), buf.size());
  const LinkResult answered = link.toDevice(Datagram(buf.begin(), buf.begin() + n), kMs, kIntruder);
  ASSERT_GT(answered.reply_size, 0u);
  EXPECT_EQ(answered.refusal, RefuseReason::kBusy);
  EXPECT_EQ(link.device.getStats().hellos, hellos_bound + 1);
  // Within the default refuse interval (10 ms): the same reason's budget is spent.
  intruder.reconnect();  // a fresh nonce at once
  n = intruder.makeHello(kMs, buf.data(), buf.size());
  const LinkResult silenced =
      link.toDevice(Datagram(buf.begin(), buf.begin() + n), 2 * kMs, kIntruder);
  EXPECT_EQ(silenced.reply_size, 0u);
  EXPECT_EQ(silenced.refusal, RefuseReason::kNone);
  EXPECT_EQ(link.device.getStats().hellos, hellos_bound + 1);
  EXPECT_EQ(link.device.getStats().hellos_unanswered, 1u);  // taken, counted once
  EXPECT_EQ(link.device.getStats().refusals_rate_limited, 1u);
}

// Without a key the seen-Hello ring protects nothing (an intruder draws fresh nonces), so it is
// not scanned: a Hello repeated without a key is answered as any Hello (its node's pending
// session again), never dropped as a replay.
TEST(LinkSession, WithoutAKeyARepeatedHelloIsAnsweredNotDroppedAsAReplay) {
  Link link;
  const Datagram hello = link.hello(0);
  ASSERT_EQ(link.toDevice(hello, 0).event, LinkEvent::kHandshake);
  const WelcomePacket first = decodeWelcome(link.reply);
  const LinkResult again = link.toDevice(hello, kMs);
  EXPECT_EQ(again.event, LinkEvent::kHandshake) << toString(again.reject);
  ASSERT_GT(again.reply_size, 0u);
  EXPECT_EQ(decodeWelcome(link.reply).session, first.session);
  EXPECT_EQ(link.device.getStats().rejects.get(LinkReject::kReplayedHello), 0u);
}

TEST(LinkSession, StatsAddEveryCounter) {
  LinkSessionStats a, b;
  b.rejects.by_reason[static_cast<std::size_t>(LinkReject::kBadTag)] = 2;
  b.rejects.malformed_by_status[1] = 3;
  b.accepted = 5;
  b.lost = 7;
  b.sessions_started = 11;
  b.sessions_ended = 13;
  b.hellos = 17;
  b.hellos_unanswered = 31;
  b.reconnects = 19;  // left out by the device-sim's hand-written sum
  b.refusals_rate_limited = 23;
  b.refusals[static_cast<std::size_t>(RefuseReason::kBusy)] = 29;
  a += b;
  a += b;
  EXPECT_EQ(a.rejects.get(LinkReject::kBadTag), 4u);
  EXPECT_EQ(a.rejects.malformed_by_status[1], 6u);
  EXPECT_EQ(a.accepted, 10u);
  EXPECT_EQ(a.lost, 14u);
  EXPECT_EQ(a.sessions_started, 22u);
  EXPECT_EQ(a.sessions_ended, 26u);
  EXPECT_EQ(a.hellos, 34u);
  EXPECT_EQ(a.hellos_unanswered, 62u);
  EXPECT_EQ(a.reconnects, 38u);
  EXPECT_EQ(a.refusals_rate_limited, 46u);
  EXPECT_EQ(a.refusals[static_cast<std::size_t>(RefuseReason::kBusy)], 58u);
}

TEST(LinkSession, ANonceRingHoldsItsLastNNonces) {
  NonceRing<3> ring;
  const auto nonce = [](std::uint8_t k) {
    Nonce n{};
    n[0] = k;
    return n;
  };
  EXPECT_TRUE(ring.empty());
  EXPECT_FALSE(ring.contains(Nonce{}));  // the empty ring's zero slots are not nonces
  for (std::uint8_t k = 1; k <= 4; ++k) ring.push(nonce(k));
  EXPECT_FALSE(ring.empty());
  EXPECT_FALSE(ring.contains(nonce(1)));  // the oldest, forgotten
  for (std::uint8_t k = 2; k <= 4; ++k) EXPECT_TRUE(ring.contains(nonce(k))) << int(k);
  ring.clear();
  EXPECT_TRUE(ring.empty());
  EXPECT_FALSE(ring.contains(nonce(4)));
}

// Issue 14 follow-up: the Refuse rate limit was shared by all reasons, so a flood of
// unknown-session setpoints took every reply and a second node's Hello got no "busy".
TEST(LinkSession, AFloodOfUnknownSessionSetpointsLeavesTheBusyBudgetToASecondNode) {
  Link link;
  link.connect(0);
  const DeviceLinkConfig config;
  const auto interval_ns = static_cast<std::int64_t>(config.refuse_interval_s * 1e9);
  // The flood: one unknown-session setpoint every microsecond, for a whole budget period.
  SetpointPacket forged;
  forged.session = link.node.getSessionId() ^ 1u;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::int64_t t0 = kMs;
  std::uint64_t flood = 0;
  for (std::int64_t t = t0; t < t0 + interval_ns; t += 1000) {
    forged.sequence = ++flood;
    const std::size_t n = encode(forged, buf.data(), buf.size());
    link.toDevice(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), t, kIntruder);
  }
  const LinkSessionStats& stats = link.device.getStats();
  ASSERT_EQ(stats.refusals[static_cast<std::size_t>(RefuseReason::kUnknownSession)], 1u)
      << "one unknown-session reply per period";
  ASSERT_EQ(stats.refusals_rate_limited, flood - 1);
  // A second node's Hello in the middle of that period: told busy at once, whatever the flood.
  NodeLinkSession second(kDevice, nullptr);
  const std::size_t n = second.makeHello(0, buf.data(), buf.size());
  const LinkResult r = link.toDevice(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)),
                                     t0 + interval_ns / 2, kOtherNode);
  EXPECT_EQ(r.refusal, RefuseReason::kBusy);
  ASSERT_GT(r.reply_size, 0u) << "the flood spent the busy budget";
  EXPECT_EQ(decodeRefuse(link.reply).reason, RefuseReason::kBusy);
  // Its own budget is bounded too: a second Hello within the period gets no reply.
  const std::size_t m = second.makeHello(100 * kMs, buf.data(), buf.size());  // a new Hello is due
  EXPECT_EQ(link.toDevice(Datagram(buf.begin(), buf.begin() + static_cast<long>(m)),
                          t0 + interval_ns / 2 + 1000, kOtherNode)
                .reply_size,
            0u);
  EXPECT_EQ(stats.refusals[static_cast<std::size_t>(RefuseReason::kBusy)], 1u);
}

TEST(LinkSession, ForeignAndWrongSessionSetpointsAreRejectedAndCountedByReason) {
  Link link;
  link.connect(0);
  const Datagram good = link.nodeSetpoint(0.05);
  // An intruder that read the session id (no key) sends it from its own address.
  EXPECT_EQ(link.toDevice(good, kMs, kIntruder).reject, LinkReject::kForeignSource);
  EXPECT_TRUE(link.reply.empty());
  // A guessed session from the node's own address (or any): wrong session, Refuse(unknown).
  SetpointPacket forged;
  forged.session = link.node.getSessionId() ^ 1u;
  forged.sequence = 1000;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = encode(forged, buf.data(), buf.size());
  const Datagram wrong(buf.begin(), buf.begin() + static_cast<long>(n));
  LinkResult r = link.toDevice(wrong, 2 * kMs, kIntruder);
  EXPECT_EQ(r.reject, LinkReject::kWrongSession);
  EXPECT_EQ(r.refusal, RefuseReason::kUnknownSession);
  EXPECT_EQ(decodeRefuse(link.reply).session, forged.session);  // echoed: the sender's own
  // The next within refuse_interval_s (10 ms) gets no answer, counted.
  r = link.toDevice(wrong, 5 * kMs, kIntruder);
  EXPECT_EQ(r.reject, LinkReject::kWrongSession);
  EXPECT_EQ(r.reply_size, 0u);
  EXPECT_EQ(link.device.getStats().refusals_rate_limited, 1u);
  r = link.toDevice(wrong, 12 * kMs, kIntruder);
  EXPECT_GT(r.reply_size, 0u);

  // None of it moved the robot: the device still takes the node's setpoints, in order.
  EXPECT_EQ(link.toDevice(good, 13 * kMs).event, LinkEvent::kAccepted);
  EXPECT_EQ(link.setpoint.X_HF_setpoint.translation().x(), 0.05);
  const LinkRejectCounts& c = link.device.getStats().rejects;
  EXPECT_EQ(c.get(LinkReject::kForeignSource), 1u);
  EXPECT_EQ(c.get(LinkReject::kWrongSession), 3u);
  EXPECT_EQ(c.total(), 4u);
  EXPECT_EQ(link.device.getStats().accepted, 2u);
}

TEST(LinkSession, SpoofedAndForeignReadingsAreRejectedAtTheNode) {
  Link link;
  link.connect(0);
  const Datagram s = link.deviceSensor(5.0);
  EXPECT_EQ(link.toNode(s, kMs, kIntruder).reject, LinkReject::kForeignSource);
  SensorPacket spoof;
  spoof.session = link.node.getSessionId() + 1;
  spoof.sequence = 99;
  spoof.wrench_F_H[0] = 900.0;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = encode(spoof, buf.data(), buf.size());
  EXPECT_EQ(link.toNode(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), kMs).reject,
            LinkReject::kWrongSession);
  link.sensor.wrench_F_H[0] = -1.0;
  EXPECT_EQ(link.toNode(s, kMs).event, LinkEvent::kAccepted);
  EXPECT_EQ(link.sensor.wrench_F_H[0], 5.0);
  EXPECT_EQ(link.node.getStats().rejects.get(LinkReject::kForeignSource), 1u);
  EXPECT_EQ(link.node.getStats().rejects.get(LinkReject::kWrongSession), 1u);
  // Setpoints and Hellos are never for the node.
  EXPECT_EQ(link.toNode(link.nodeSetpoint(0.0), kMs).reject, LinkReject::kUnexpectedType);
}

TEST(LinkSession, ReplaysOfTheSameSessionAreDuplicateOrStale) {
  Link link;
  link.connect(0);
  std::vector<Datagram> setpoints, readings;
  for (int k = 0; k < 5; ++k) {
    setpoints.push_back(link.nodeSetpoint(0.01 * k));
    readings.push_back(link.deviceSensor(k));
  }
  for (const Datagram& d : setpoints) ASSERT_EQ(link.toDevice(d, kMs).event, LinkEvent::kAccepted);
  for (const Datagram& d : readings) ASSERT_EQ(link.toNode(d, kMs).event, LinkEvent::kAccepted);
  // The capture played back: the newest is a duplicate, the others stale.
  for (const Datagram& d : setpoints)
    EXPECT_EQ(link.toDevice(d, 2 * kMs).event, LinkEvent::kRejected);
  for (const Datagram& d : readings) EXPECT_EQ(link.toNode(d, 2 * kMs).event, LinkEvent::kRejected);
  for (const LinkSessionStats* s : {&link.device.getStats(), &link.node.getStats()}) {
    EXPECT_EQ(s->rejects.get(LinkReject::kDuplicate), 1u);
    EXPECT_EQ(s->rejects.get(LinkReject::kStale), 4u);
  }
  EXPECT_EQ(link.setpoint.X_HF_setpoint.translation().x(), 0.04);  // the newest, unchanged
}

TEST(LinkSession, ReplaysOfAnOldSessionAreWrongSessionAndItsRefusalEndsNothing) {
  Link link;
  link.connect(0);
  const std::uint64_t old_session = link.node.getSessionId();
  std::vector<Datagram> old_setpoints, old_readings;
  for (int k = 0; k < 3; ++k) {
    old_setpoints.push_back(link.nodeSetpoint(0.3));
    old_readings.push_back(link.deviceSensor(300.0));
  }
  // The node starts a new session (its own decision), the device binds it.
  link.node.reconnect();
  EXPECT_EQ(link.node.getStats().sessions_ended, 1u);
  link.connect(10 * kMs);
  ASSERT_NE(link.node.getSessionId(), old_session);
  EXPECT_EQ(link.device.getStats().sessions_ended, 1u);  // the old binding, replaced

  for (const Datagram& d : old_readings) {
    EXPECT_EQ(link.toNode(d, 20 * kMs).reject, LinkReject::kWrongSession);
  }
  // Old setpoints replayed from the node's address: the device refuses them as unknown, and
  // that refusal (it echoes the old session) does not end the node's current session.
  const LinkResult r = link.toDevice(old_setpoints[0], 20 * kMs);
  EXPECT_EQ(r.reject, LinkReject::kWrongSession);
  ASSERT_FALSE(link.reply.empty());
  EXPECT_EQ(decodeRefuse(link.reply).session, old_session);
  EXPECT_EQ(link.toNode(link.reply, 20 * kMs).reject, LinkReject::kWrongSession);
  EXPECT_TRUE(link.node.isBound());
  EXPECT_TRUE(link.device.isBound());
  EXPECT_EQ(link.toDevice(link.nodeSetpoint(0.1), 21 * kMs).event, LinkEvent::kAccepted);
}

TEST(LinkSession, RefuseUnknownSessionEndsTheNodesSessionOnlyWhenItEchoesItsOwnId) {
  Link link;
  link.connect(0);
  const std::uint64_t session = link.node.getSessionId();
  auto refusal = [](std::uint64_t s) {
    RefusePacket r;
    r.session = s;
    r.sequence = 7;
    r.reason = RefuseReason::kUnknownSession;
    std::array<std::uint8_t, kMaxPacketSize> buf{};
    const std::size_t n = encode(r, buf.data(), buf.size());
    return Datagram(buf.begin(), buf.begin() + static_cast<long>(n));
  };
  // A blind intruder's guesses, and the right id from a foreign address: nothing ends.
  EXPECT_EQ(link.toNode(refusal(session + 1), kMs).reject, LinkReject::kWrongSession);
  EXPECT_EQ(link.toNode(refusal(0), kMs).reject, LinkReject::kWrongSession);
  EXPECT_EQ(link.toNode(refusal(session), kMs, kIntruder).reject, LinkReject::kForeignSource);
  EXPECT_TRUE(link.node.isBound());
  // From the device, echoing the node's session: the session ends, the node connects again.
  const LinkResult r = link.toNode(refusal(session), 2 * kMs);
  EXPECT_EQ(r.event, LinkEvent::kSessionEnded);
  EXPECT_FALSE(link.node.isBound());
  EXPECT_EQ(link.node.getSessionId(), 0u);
  EXPECT_EQ(link.node.getStats().sessions_ended, 1u);
  EXPECT_FALSE(link.hello(2 * kMs).empty());  // at once
}

TEST(LinkSession, TheDeviceEndsTheBindingAfterItsTimeoutAndTheNodeReconnects) {
  DeviceLinkConfig config;
  config.session_timeout_s = 0.1;
  Link link(nullptr, nullptr, config);
  link.connect(0);
  const std::uint64_t first = link.node.getSessionId();
  EXPECT_FALSE(link.device.update(100 * kMs));  // exactly the timeout: still bound
  EXPECT_TRUE(link.device.isBound());
  EXPECT_TRUE(link.device.update(100 * kMs + 1));
  EXPECT_FALSE(link.device.isBound());
  EXPECT_FALSE(link.device.update(200 * kMs));  // ends once
  EXPECT_EQ(link.device.getStats().sessions_ended, 1u);
  EXPECT_TRUE(link.deviceSensor(1.0).empty());  // nobody to send readings to

  // The node, unaware, sends its next setpoint: refused as unknown, which ends its session.
  const LinkResult r = link.toDevice(link.nodeSetpoint(0.1), 300 * kMs);
  EXPECT_EQ(r.reject, LinkReject::kWrongSession);
  ASSERT_FALSE(link.reply.empty());
  EXPECT_EQ(link.toNode(link.reply, 300 * kMs).event, LinkEvent::kSessionEnded);
  link.connect(301 * kMs);
  EXPECT_NE(link.node.getSessionId(), first);
  EXPECT_EQ(link.node.getStats().sessions_started, 2u);
}

TEST(LinkSession, ASetpointAfterTheTimeoutDoesNotReviveTheBindingEvenBeforeUpdate) {
  // A bridge whose loop was late (no update() call during the gap): the binding is over all the
  // same, and the late setpoint is refused as of an unknown session.
  DeviceLinkConfig config;
  config.session_timeout_s = 0.1;
  Link link(nullptr, nullptr, config);
  link.connect(0);
  const LinkResult r = link.toDevice(link.nodeSetpoint(0.1), 100 * kMs + 1);
  EXPECT_EQ(r.reject, LinkReject::kWrongSession);
  EXPECT_EQ(r.refusal, RefuseReason::kUnknownSession);
  EXPECT_FALSE(link.device.isBound());
  EXPECT_EQ(link.device.getStats().sessions_ended, 1u);
  EXPECT_FALSE(link.device.update(100 * kMs + 2));  // already ended, counted once
}

TEST(LinkSession, AWelcomeNotFollowedBySetpointsExpiresAndAnotherNodeCanBind) {
  DeviceLinkConfig config;
  config.session_timeout_s = 0.1;
  Link link(nullptr, nullptr, config);
  // Two nodes ask while the device is unbound: both are welcomed, the first setpoint binds.
  NodeLinkSession other(kDevice, nullptr);
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  std::size_t n = other.makeHello(0, buf.data(), buf.size());
  ASSERT_EQ(
      link.toDevice(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), 0, kOtherNode).event,
      LinkEvent::kHandshake);
  SensorPacket unused;
  ASSERT_EQ(other.receive(link.reply.data(), link.reply.size(), kDevice, 0, unused).event,
            LinkEvent::kSessionStarted);
  link.connect(kMs);  // the node binds first
  // The other node's session is void now: its setpoint is refused as unknown, it reconnects
  // and is told busy.
  SetpointPacket p;
  n = other.encodeSetpoint(p, buf.data(), buf.size());
  EXPECT_EQ(
      link.toDevice(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), 2 * kMs, kOtherNode)
          .reject,
      LinkReject::kWrongSession);
  EXPECT_EQ(other.receive(link.reply.data(), link.reply.size(), kDevice, 2 * kMs, unused).event,
            LinkEvent::kSessionEnded);
  n = other.makeHello(2 * kMs, buf.data(), buf.size());
  EXPECT_EQ(
      link.toDevice(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), 2 * kMs, kOtherNode)
          .refusal,
      RefuseReason::kBusy);
  EXPECT_EQ(link.device.getNode(), kNode);
}

TEST(LinkSession, WithAKeyTamperedUntaggedAndOtherKeyDatagramsAreRejected) {
  auto key_node = makeAuth('5'), key_device = makeAuth('5'), other_key = makeAuth('6');
  Link link(key_node.get(), key_device.get());
  link.connect(0);
  Datagram setpoint = link.nodeSetpoint(0.1);
  Datagram reading = link.deviceSensor(1.0);
  ASSERT_EQ(setpoint.size(), kSetpointPacketSize + kTagSize);
  ASSERT_EQ(reading.size(), kSensorPacketSize + kTagSize);

  // One tampered byte in the payload: rejected by both.
  Datagram bad = setpoint;
  bad[40] ^= 0x01;
  EXPECT_EQ(link.toDevice(bad, kMs).reject, LinkReject::kBadTag);
  bad = reading;
  bad[40] ^= 0x01;
  EXPECT_EQ(link.toNode(bad, kMs).reject, LinkReject::kBadTag);
  // The tag cut off and the flag cleared: a valid untagged packet, rejected as untagged.
  bad = reading;
  bad.resize(kSensorPacketSize);
  bad[kHeaderFlagsOffset] = 0;
  EXPECT_EQ(link.toNode(bad, kMs).reject, LinkReject::kUntagged);
  // An intruder who read the session id and seals with its own key.
  SensorPacket forged;
  forged.session = link.node.getSessionId();
  forged.sequence = 1000;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  std::size_t n = encode(forged, buf.data(), buf.size());
  n = other_key->seal(buf.data(), n, buf.size());
  EXPECT_EQ(link.toNode(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), kMs).reject,
            LinkReject::kBadTag);

  // The genuine ones still pass, once.
  EXPECT_EQ(link.toDevice(setpoint, 2 * kMs).event, LinkEvent::kAccepted);
  EXPECT_EQ(link.toNode(reading, 2 * kMs).event, LinkEvent::kAccepted);
  EXPECT_EQ(link.toNode(reading, 2 * kMs).reject, LinkReject::kDuplicate);
  EXPECT_EQ(link.node.getStats().rejects.get(LinkReject::kBadTag), 2u);
  EXPECT_EQ(link.node.getStats().rejects.get(LinkReject::kUntagged), 1u);
  EXPECT_EQ(link.device.getStats().rejects.get(LinkReject::kBadTag), 1u);
}

TEST(LinkSession, WithAKeyAnIntruderCannotBindAnUnboundDevice) {
  auto key = makeAuth('5'), wrong = makeAuth('9');
  Link link(wrong.get(), key.get());  // the "node" here is the intruder with another key
  const Datagram hello = link.hello(0);
  EXPECT_EQ(link.toDevice(hello, 0).reject, LinkReject::kBadTag);
  EXPECT_TRUE(link.reply.empty());  // a forger is told nothing
  Link plain(nullptr, key.get());
  EXPECT_EQ(plain.toDevice(plain.hello(0), 0).reject, LinkReject::kUntagged);
  EXPECT_FALSE(plain.device.isBound());
  EXPECT_EQ(plain.device.getStats().hellos, 0u);
}

TEST(LinkSession, AKeyOnOneSideOnlyIsRefusedWithAReasonSayingSo) {
  auto key = makeAuth('5');
  {
    Link link(key.get(), nullptr);  // the node has a key, the device has none
    const LinkResult r = link.toDevice(link.hello(0), 0);
    EXPECT_EQ(r.reject, LinkReject::kUnexpectedTag);
    EXPECT_EQ(r.refusal, RefuseReason::kTagUnexpected);
    EXPECT_EQ(link.toNode(link.reply, 0).event, LinkEvent::kRefused);
    EXPECT_EQ(link.node.getLastRefusal(), RefuseReason::kTagUnexpected);
    EXPECT_STREQ(toString(link.node.getLastRefusal()),
                 "the device has no key and the datagram had a tag");
    EXPECT_FALSE(link.node.isBound());
    EXPECT_EQ(link.device.getStats().rejects.get(LinkReject::kUnexpectedTag), 1u);
  }
  {
    Link link(nullptr, key.get());  // the device has a key, the node has none
    const LinkResult r = link.toDevice(link.hello(0), 0);
    EXPECT_EQ(r.reject, LinkReject::kUntagged);
    EXPECT_EQ(r.refusal, RefuseReason::kTagRequired);
    EXPECT_EQ(link.toNode(link.reply, 0).event, LinkEvent::kRefused);
    EXPECT_EQ(link.node.getLastRefusal(), RefuseReason::kTagRequired);
    EXPECT_STREQ(toString(LinkReject::kUntagged), "no tag but this side has a key");
    EXPECT_EQ(link.device.getStats().rejects.get(LinkReject::kUntagged), 1u);
    EXPECT_EQ(link.node.getStats().refusals[static_cast<std::size_t>(RefuseReason::kTagRequired)],
              1u);
  }
  {
    // A keyless node receiving a keyed device's tagged reading (say, after a mix-up).
    auto k2 = makeAuth('5');
    Link keyed(k2.get(), key.get());
    keyed.connect(0);
    NodeLinkSession keyless(kDevice, nullptr);
    const Datagram s = keyed.deviceSensor(1.0);
    SensorPacket unused;
    EXPECT_EQ(keyless.receive(s.data(), s.size(), kDevice, 0, unused).reject,
              LinkReject::kUnexpectedTag);
  }
}

TEST(LinkSession, AVersion1PeerIsRefusedAsVersion1) {
  Link link;
  // A version 1 SetpointPacket (360 bytes) and SensorPacket (144 bytes): the v1 header only.
  Datagram setpoint_v1(360, 0), sensor_v1(144, 0);
  const std::uint8_t v1[] = {0x48, 0x54, 0x57, 0x4E, 0x01, 0x00, 0x02, 0x00, 0x01};
  std::memcpy(setpoint_v1.data(), v1, sizeof v1);
  std::memcpy(sensor_v1.data(), v1, sizeof v1);
  sensor_v1[6] = 1;
  const LinkResult r = link.toDevice(setpoint_v1, 0);
  EXPECT_EQ(r.reject, LinkReject::kVersion1);
  EXPECT_EQ(r.status, DecodeStatus::kVersion1);
  EXPECT_EQ(decodeRefuse(link.reply).reason, RefuseReason::kVersion);
  EXPECT_EQ(link.toNode(sensor_v1, 0).reject, LinkReject::kVersion1);
  EXPECT_EQ(link.node.getStats().rejects.get(LinkReject::kVersion1), 1u);
  EXPECT_EQ(link.device.getStats().rejects.get(LinkReject::kVersion1), 1u);
  EXPECT_EQ(link.node.getStats().rejects.get(LinkReject::kMalformed), 0u);
}

// The node's lost-device message names the last refusal and any version 1 peer: a busy refusal
// and a stray v1 datagram before a session started were named as the cause of its loss later.
TEST(LinkSession, ASessionStartForgetsTheRefusalsAndVersion1PeersBeforeIt) {
  Link other;  // a device bound to another node refuses ours busy
  other.connect(0);
  NodeLinkSession node(kDevice, nullptr);
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = node.makeHello(kMs, buf.data(), buf.size());
  const LinkResult busy = other.toDevice(Datagram(buf.begin(), buf.begin() + n), kMs, kIntruder);
  ASSERT_EQ(busy.refusal, RefuseReason::kBusy);
  SensorPacket sensor;
  ASSERT_EQ(node.receive(other.reply.data(), other.reply.size(), kDevice, kMs, sensor).event,
            LinkEvent::kRefused);
  Datagram sensor_v1(144, 0);
  const std::uint8_t v1[] = {0x48, 0x54, 0x57, 0x4E, 0x01, 0x00, 0x01, 0x00, 0x01};
  std::memcpy(sensor_v1.data(), v1, sizeof v1);
  ASSERT_EQ(node.receive(sensor_v1.data(), sensor_v1.size(), kDevice, kMs, sensor).reject,
            LinkReject::kVersion1);
  EXPECT_EQ(node.getLastRefusal(), RefuseReason::kBusy);
  EXPECT_EQ(node.getVersion1SinceSessionStart(), 1u);

  // The device it asked is free now: the session starts, and nothing before it is reported.
  DeviceLinkSession device(nullptr);
  node.reconnect();
  const std::size_t m = node.makeHello(2 * kMs, buf.data(), buf.size());
  std::array<std::uint8_t, kMaxPacketSize> reply{};
  SetpointPacket setpoint;
  const LinkResult welcomed =
      device.receive(buf.data(), m, kNode, 2 * kMs, setpoint, reply.data(), reply.size());
  ASSERT_GT(welcomed.reply_size, 0u);
  ASSERT_EQ(node.receive(reply.data(), welcomed.reply_size, kDevice, 2 * kMs, sensor).event,
            LinkEvent::kSessionStarted);
  EXPECT_EQ(node.getLastRefusal(), RefuseReason::kNone);
  EXPECT_EQ(node.getVersion1SinceSessionStart(), 0u);
  EXPECT_EQ(node.getStats().rejects.get(LinkReject::kVersion1), 1u) << "still counted";
}

TEST(LinkSession, MalformedDatagramsAreCountedByDecodeStatus) {
  Link link;
  link.connect(0);
  Datagram s = link.deviceSensor(1.0);
  s.pop_back();
  EXPECT_EQ(link.toNode(s, 0).status, DecodeStatus::kWrongSize);
  s = link.deviceSensor(1.0);
  s[3] = 'X';
  EXPECT_EQ(link.toNode(s, 0).status, DecodeStatus::kBadMagic);
  s = link.deviceSensor(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(link.toNode(s, 0).status, DecodeStatus::kNotFinite);
  const LinkRejectCounts& c = link.node.getStats().rejects;
  EXPECT_EQ(c.get(LinkReject::kMalformed), 3u);
  EXPECT_EQ(c.malformed_by_status[static_cast<std::size_t>(DecodeStatus::kWrongSize)], 1u);
  EXPECT_EQ(c.malformed_by_status[static_cast<std::size_t>(DecodeStatus::kBadMagic)], 1u);
  EXPECT_EQ(c.malformed_by_status[static_cast<std::size_t>(DecodeStatus::kNotFinite)], 1u);
  EXPECT_EQ(link.toNode(Datagram{}, 0).status, DecodeStatus::kWrongSize);
}

TEST(LinkSession, ARehelloOfTheBoundNodeMovesTheBindingToItsNewSession) {
  Link link;
  link.connect(0);
  const std::uint64_t old_session = link.node.getSessionId();
  const Datagram old_setpoint = link.nodeSetpoint(0.1);
  link.node.reconnect();
  link.connect(kMs);  // Hello from the bound endpoint: welcomed, not refused busy
  EXPECT_NE(link.device.getSessionId(), old_session);
  EXPECT_EQ(link.toDevice(old_setpoint, 2 * kMs).reject, LinkReject::kWrongSession);
}

// Issue 14 follow-up: a bridge that reset its sequence but kept its session sent only stale
// samples, and the node never left that session. No sample taken for reconnect_timeout_s, and
// the node starts a new handshake, which its bound device welcomes (another node stays busy).
TEST(LinkSession, NoSampleTakenForTheReconnectTimeoutStartsANewHandshakeTheDeviceWelcomes) {
  Link link;
  link.connect(0);
  const std::uint64_t old_session = link.node.getSessionId();
  const auto timeout_ns = static_cast<std::int64_t>(NodeLinkConfig{}.reconnect_timeout_s * 1e9);
  // Samples taken keep the session: one every ms for two timeouts.
  std::int64_t t = 0;
  // The node sends a setpoint every cycle throughout, as HapticNode does, so the device stays
  // bound whatever its session timeout.
  for (; t < 2 * timeout_ns; t += kMs) {
    ASSERT_EQ(link.toNode(link.deviceSensor(1.0), t).event, LinkEvent::kAccepted);
    ASSERT_FALSE(link.node.update(t));
    ASSERT_EQ(link.toDevice(link.nodeSetpoint(0.0), t).event, LinkEvent::kAccepted);
  }
  // The bridge resets its sequence: the same session, numbered from 1 again, all stale.
  const std::int64_t last_taken = t - kMs;
  SensorPacket p;
  p.session = old_session;
  p.status = SensorPacket::kDeviceReady;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  for (std::uint64_t seq = 1; t <= last_taken + timeout_ns; t += kMs, ++seq) {
    p.sequence = seq;
    const std::size_t n = encode(p, buf.data(), buf.size());
    const LinkResult r = link.toNode(Datagram(buf.begin(), buf.begin() + static_cast<long>(n)), t);
    ASSERT_EQ(r.reject, LinkReject::kStale);
    ASSERT_FALSE(link.node.update(t)) << "before the timeout";
    ASSERT_EQ(link.toDevice(link.nodeSetpoint(0.0), t).event, LinkEvent::kAccepted);
  }
  EXPECT_TRUE(link.node.update(last_taken + timeout_ns + 1));
  EXPECT_FALSE(link.node.isBound());
  EXPECT_EQ(link.node.getStats().reconnects, 1u);
  EXPECT_FALSE(link.node.update(last_taken + timeout_ns + 2)) << "once: it is connecting now";
  // The new Hello comes from the bound endpoint: welcomed. Another node's Hello is refused busy.
  t = last_taken + timeout_ns + 2;
  const Datagram hello = link.hello(t);
  ASSERT_FALSE(hello.empty()) << "the Hello is sent at once";
  NodeLinkSession other_node(kDevice, nullptr);
  std::array<std::uint8_t, kMaxPacketSize> other_hello{};
  const std::size_t other_len = other_node.makeHello(t, other_hello.data(), other_hello.size());
  EXPECT_EQ(
      link.toDevice(Datagram(other_hello.begin(), other_hello.begin() + other_len), t, kOtherNode)
          .refusal,
      RefuseReason::kBusy);
  ASSERT_EQ(link.toDevice(hello, t).event, LinkEvent::kHandshake);
  ASSERT_EQ(peekType(link.reply.data(), link.reply.size()), PacketType::kWelcome);
  ASSERT_EQ(link.toNode(link.reply, t).event, LinkEvent::kSessionStarted);
  const LinkResult first = link.toDevice(link.nodeSetpoint(0.0), t);
  EXPECT_TRUE(first.new_session) << "the device rebinds its node in the new session";
  EXPECT_NE(link.device.getSessionId(), old_session);
  EXPECT_EQ(link.device.getSessionId(), link.node.getSessionId());
  EXPECT_EQ(link.device.getNode(), kNode);
  // Silence ends a session too: nothing at all for the timeout.
  EXPECT_FALSE(link.node.update(t + timeout_ns));
  EXPECT_TRUE(link.node.update(t + timeout_ns + 1));
  EXPECT_EQ(link.node.getStats().reconnects, 2u);
}

TEST(LinkSession, BadSettingsAreRefusedNamingThem) {
  // Each setting of the node's end, out of its range: refused naming it and its value.
  auto refusedNaming = [](const char* name, double NodeLinkConfig::*field, double bad) {
    NodeLinkConfig c;
    c.*field = bad;
    try {
      NodeLinkSession s(kDevice, nullptr, c);
      ADD_FAILURE() << name << " = " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(name) + " = ", 0), 0u) << e.what();
    }
  };
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity(), 61.0}) {
    refusedNaming("hello_interval_s", &NodeLinkConfig::hello_interval_s, bad);
  }
  for (double bad : {0.0, -1.0, std::nan(""), kMaxReconnectTimeout_s * 2}) {
    refusedNaming("reconnect_timeout_s", &NodeLinkConfig::reconnect_timeout_s, bad);
  }
  DeviceLinkConfig d;
  d.session_timeout_s = 3601.0;
  EXPECT_THROW(DeviceLinkSession(nullptr, d), std::invalid_argument);
  d = DeviceLinkConfig{};
  d.refuse_interval_s = -0.1;
  EXPECT_THROW(DeviceLinkSession(nullptr, d), std::invalid_argument);
  d.refuse_interval_s = 0.0;  // allowed: every refusal answered
  EXPECT_NO_THROW(DeviceLinkSession(nullptr, d));
}

TEST(LinkSession, ToStringCoversEveryReject) {
  for (std::size_t k = 0; k < kNumLinkRejects; ++k) {
    EXPECT_STRNE(toString(static_cast<LinkReject>(k)), "unknown link reject") << k;
  }
  EXPECT_STREQ(toString(static_cast<LinkReject>(kNumLinkRejects)), "unknown link reject");
}

// Every datagram of a running session, accepted or rejected, allocates nothing: neither through
// operator new nor inside libcrypto.
void expectNoAllocationPerDatagram(PacketAuthenticator* node_key, PacketAuthenticator* device_key) {
  ASSERT_TRUE(g_crypto_counting) << "CRYPTO_set_mem_functions came too late";
  Link link(node_key, device_key);
  link.connect(0);
  std::array<std::uint8_t, kMaxPacketSize> set{}, sen{}, reply{};
  SetpointPacket setpoint;
  SensorPacket sensor;
  SetpointPacket got_setpoint;
  SensorPacket got_sensor;
  std::uint64_t accepted = 0, rejected = 0;
  const std::uint64_t before = getAllocationCount();
  const std::uint64_t crypto_before = getCryptoAllocationCount();
  for (int k = 1; k <= 1000; ++k) {
    const std::int64_t t = k * kMs;
    setpoint.X_HF_setpoint.translation().x() = 1e-4 * k;
    const std::size_t ns = link.node.encodeSetpoint(setpoint, set.data(), set.size());
    sensor.wrench_F_H[2] = k;
    const std::size_t nr = link.device.encodeSensor(sensor, sen.data(), sen.size());
    const LinkResult a =
        link.device.receive(set.data(), ns, kNode, t, got_setpoint, reply.data(), reply.size());
    const LinkResult b = link.node.receive(sen.data(), nr, kDevice, t, got_sensor);
    accepted += (a.event == LinkEvent::kAccepted) + (b.event == LinkEvent::kAccepted);
    // Rejects: a replay (duplicate), a foreign source, a tampered byte, an unknown session.
    const LinkResult c =
        link.device.receive(set.data(), ns, kNode, t, got_setpoint, reply.data(), reply.size());
    const LinkResult d = link.node.receive(sen.data(), nr, kIntruder, t, got_sensor);
    sen[60] ^= 1;
    const LinkResult e = link.node.receive(sen.data(), nr, kDevice, t, got_sensor);
    set[8] ^= 1;  // the session id
    const LinkResult f =
        link.device.receive(set.data(), ns, kNode, t, got_setpoint, reply.data(), reply.size());
    rejected += (c.event == LinkEvent::kRejected) + (d.event == LinkEvent::kRejected) +
                (e.event == LinkEvent::kRejected) + (f.event == LinkEvent::kRejected);
    link.device.update(t);
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_EQ(getCryptoAllocationCount() - crypto_before, 0u);
  EXPECT_EQ(accepted, 2000u);
  EXPECT_EQ(rejected, 4000u);
  EXPECT_EQ(got_sensor.wrench_F_H[2], 1000.0);
}

TEST(LinkSession, NoAllocationPerDatagramWithoutAKey) {
  expectNoAllocationPerDatagram(nullptr, nullptr);
}

TEST(LinkSession, NoAllocationPerDatagramWithAKey) {
  auto a = makeAuth('3'), b = makeAuth('3');
  expectNoAllocationPerDatagram(a.get(), b.get());
}

TEST(LinkSession, HandshakesAllocateNothing) {
  // Hello and Welcome draw random bytes (fillRandom, the kernel's getrandom): a thousand
  // handshakes allocate nothing, in operator new or inside libcrypto.
  Link link;
  link.connect(0);
  const std::uint64_t before = getAllocationCount();
  const std::uint64_t crypto_before = getCryptoAllocationCount();
  std::array<std::uint8_t, kMaxPacketSize> buf{}, reply{};
  SetpointPacket unused;
  SensorPacket unused_sensor;
  int welcomed = 0;
  for (int k = 1; k <= 1000; ++k) {
    link.node.reconnect();
    const std::int64_t t = k * 100 * kMs;
    const std::size_t n = link.node.makeHello(t, buf.data(), buf.size());
    const LinkResult r =
        link.device.receive(buf.data(), n, kNode, t, unused, reply.data(), reply.size());
    welcomed += link.node.receive(reply.data(), r.reply_size, kDevice, t, unused_sensor).event ==
                LinkEvent::kSessionStarted;
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_EQ(getCryptoAllocationCount() - crypto_before, 0u);
  EXPECT_EQ(welcomed, 1000);
}

}  // namespace
}  // namespace haptictwin
