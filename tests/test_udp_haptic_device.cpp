// The node's end of the UDP bridge against a device socket the test owns, served by the
// library's DeviceLinkSession: the handshake, the newest sample of the bound session wins,
// the session id reaches the node, other sessions, replays, malformed, version 1 and foreign
// datagrams are rejected and counted (foreign ones by the kernel, the socket being connected),
// a flood is drained within one poll, keys are wired through, and nothing allocates per cycle.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "crypto_allocations.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/node/udp_haptic_device.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

PresharedKey testKey(char digit) {
  return PresharedKey::fromHex(std::string(64, digit), "test key");
}

struct Bridge {
  explicit Bridge(const PresharedKey* node_key = nullptr, const PresharedKey* device_key = nullptr)
      : device_socket(UdpSocket::bind("127.0.0.1", 0)),
        device_auth(device_key ? std::make_unique<PacketAuthenticator>(*device_key) : nullptr),
        device(device_auth.get()),
        node("127.0.0.1", device_socket.getLocalPort(), "127.0.0.1", 0, node_key) {}

  /// Lets the kernel deliver what was sent (loopback delivery is immediate in practice).
  static void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(5)); }

  /// The device's part of a cycle: every pending datagram through its session, replies sent.
  void serveDevice() {
    settle();
    std::array<std::uint8_t, kMaxPacketSize + 1> in{}, reply{};
    UdpEndpoint from;
    for (long len; (len = device_socket.receive(in.data(), in.size(), &from)) >= 0;) {
      const LinkResult r = device.receive(in.data(), static_cast<std::size_t>(len), from, now,
                                          setpoint, reply.data(), reply.size());
      if (r.event == LinkEvent::kAccepted) ++setpoints;
      if (r.reply_size > 0) device_socket.sendTo(from, reply.data(), r.reply_size);
    }
  }
  /// One node cycle: poll, then send (a Hello while connecting, else a setpoint).
  DeviceReading& cycle() {
    settle();
    node.poll(now, reading);
    node.send(now, command);
    now += 1'000'000;
    return reading;
  }
  /// Hello, Welcome, the first setpoint: bound on both sides.
  void connect() {
    cycle();        // Hello
    serveDevice();  // Welcome
    cycle();        // the Welcome taken, the first setpoint sent
    serveDevice();  // bound
    ASSERT_TRUE(node.getLinkSession().isBound());
    ASSERT_TRUE(device.isBound());
    ASSERT_EQ(node.getSessionId(), device.getSessionId());
  }
  /// A sample with this session and sequence (0: the device's own), sealed if the device has a
  /// key; returns its bytes (to replay them).
  std::vector<std::uint8_t> sample(double fx, std::uint64_t session = 0, std::uint64_t seq = 0) {
    SensorPacket p;
    p.t_device_ns = 1000;
    p.wrench_F_H << fx, 0, 0, 0, 0, 0.5;
    p.X_HF.translation() << 0.3, 0.1, 0.4;
    p.status = SensorPacket::kDeviceReady;
    std::array<std::uint8_t, kMaxPacketSize> buf{};
    std::size_t n = 0;
    if (session == 0 && seq == 0) {
      n = device.encodeSensor(p, buf.data(), buf.size());
    } else {
      p.session = session;
      p.sequence = seq;
      n = encode(p, buf.data(), buf.size());
      if (device_auth) n = device_auth->seal(buf.data(), n, buf.size());
    }
    return {buf.begin(), buf.begin() + static_cast<long>(n)};
  }
  void sendToNode(const std::vector<std::uint8_t>& bytes) {
    ASSERT_TRUE(device_socket.sendTo(node.getLocalEndpoint(), bytes.data(), bytes.size()));
  }

  UdpSocket device_socket;
  std::unique_ptr<PacketAuthenticator> device_auth;
  DeviceLinkSession device;
  UdpHapticDevice node;
  SetpointPacket setpoint;
  std::uint64_t setpoints = 0;
  DeviceReading reading;
  DeviceCommand command;
  std::int64_t now = 1'000'000'000;
};

TEST(UdpHapticDevice, HandshakesThenTakesTheNewestSampleOfItsSession) {
  Bridge b;
  EXPECT_EQ(b.node.getSessionId(), 0u);
  b.connect();
  EXPECT_EQ(b.setpoints, 1u);
  const std::uint64_t session = b.device.getSessionId();
  ASSERT_NE(session, 0u);
  b.sendToNode(b.sample(1.0, session, 1));
  b.sendToNode(b.sample(3.0, session, 3));
  b.sendToNode(b.sample(2.0, session, 2));  // overtaken: stale
  b.sendToNode(b.sample(3.0, session, 3));  // duplicate
  const DeviceReading r = b.cycle();
  EXPECT_TRUE(r.fresh);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.session_id, session) << "the session reaches the node's state machine";
  EXPECT_EQ(r.wrench_F_H[0], 3.0);
  EXPECT_EQ(r.wrench_F_H[5], 0.5);
  EXPECT_TRUE(r.X_HF.translation().isApprox(Eigen::Vector3d(0.3, 0.1, 0.4), 0.0));
  EXPECT_EQ(r.flags, SensorPacket::kDeviceReady);
  const DeviceLinkStats s = b.node.getLinkStats();
  EXPECT_EQ(s.received, 2u);
  EXPECT_EQ(s.stale, 1u);
  EXPECT_EQ(s.duplicates, 1u);
  EXPECT_EQ(s.lost, 1u);  // sequence 2 was skipped when 3 arrived
  EXPECT_EQ(s.sessions_started, 1u);
  EXPECT_EQ(s.hellos, 1u);
  // Nothing new: not fresh, the previous values kept.
  const DeviceReading again = b.cycle();
  EXPECT_FALSE(again.fresh);
  EXPECT_EQ(again.wrench_F_H[0], 3.0);
}

TEST(UdpHapticDevice, SendsHellosWhileConnectingAtTheirIntervalAndNothingElse) {
  Bridge b;
  for (int k = 0; k < 10; ++k) b.cycle();  // 10 ms of the node's clock: one Hello
  b.serveDevice();
  EXPECT_EQ(b.node.getLinkStats().hellos, 1u);
  EXPECT_EQ(b.node.getLinkStats().sent, 0u) << "no setpoint before the session";
  EXPECT_EQ(b.device.getStats().hellos, 1u);
}

// With no device listening, the connected socket hears ICMP port unreachable and the next Hello
// fails with ECONNREFUSED (and is not sent) unless a poll() consumed the error first. No poll
// here: of 2n Hellos, each sent one makes the next one fail, n in all. Those failures are
// Hellos', not setpoints' (send_errors counts setpoints only, as haptic_device.hpp says).
TEST(UdpHapticDevice, HellosThatCannotBeSentAreCountedApartFromSetpoints) {
  std::uint16_t free_port = 0;
  {
    UdpSocket probe = UdpSocket::bind("127.0.0.1", 0);  // a port that nobody listens on after this
    free_port = probe.getLocalPort();
  }
  UdpHapticDevice node("127.0.0.1", free_port);
  const DeviceCommand command;
  std::int64_t now = 1'000'000'000;
  constexpr int kHellos = 6;
  for (int k = 0; k < kHellos; ++k, now += 60'000'000) {  // > hello_interval_s: a Hello each
    node.send(now, command);
    Bridge::settle();  // the ICMP error reaches the socket
  }
  const DeviceLinkStats s = node.getLinkStats();
  EXPECT_EQ(s.hellos, static_cast<std::uint64_t>(kHellos));
  EXPECT_EQ(s.hello_send_errors, static_cast<std::uint64_t>(kHellos / 2))
      << "each Hello sent makes the next one fail";
  EXPECT_EQ(s.send_errors, 0u) << "no setpoint was sent, so none failed";
  EXPECT_EQ(s.sent, 0u);
}

TEST(UdpHapticDevice, RejectsOtherSessionsReplaysMalformedAndVersion1ByReason) {
  Bridge b;
  b.connect();
  const std::uint64_t session = b.device.getSessionId();
  const std::vector<std::uint8_t> good = b.sample(1.0);
  b.sendToNode(good);
  ASSERT_TRUE(b.cycle().fresh);
  b.sendToNode(good);                             // a replay: the same bytes again
  b.sendToNode(b.sample(9.0, session ^ 1u, 50));  // from the device's address, another session
  auto bad = b.sample(9.0, session, 60);
  bad.pop_back();  // wrong size
  b.sendToNode(bad);
  bad = b.sample(9.0, session, 61);
  for (std::size_t i = kHeaderSize + 8; i < kHeaderSize + 16; ++i) bad[i] = 0xFF;  // NaN in fx
  b.sendToNode(bad);
  bad = b.sample(9.0, session, 62);
  bad[4] = 1;  // a version 1 peer
  b.sendToNode(bad);
  const DeviceReading r = b.cycle();
  EXPECT_FALSE(r.fresh);
  EXPECT_EQ(r.wrench_F_H[0], 1.0) << "nothing of the rejected datagrams reached the reading";
  const DeviceLinkStats s = b.node.getLinkStats();
  EXPECT_EQ(s.received, 1u);
  EXPECT_EQ(s.duplicates, 1u);
  EXPECT_EQ(s.rejects.get(LinkReject::kWrongSession), 1u);
  EXPECT_EQ(s.rejects.get(LinkReject::kVersion1), 1u);
  EXPECT_EQ(s.rejected, 2u);
  EXPECT_EQ(s.rejects.malformed_by_status[static_cast<std::size_t>(DecodeStatus::kWrongSize)], 1u);
  EXPECT_EQ(s.rejects.malformed_by_status[static_cast<std::size_t>(DecodeStatus::kNotFinite)], 1u);
  EXPECT_EQ(s.rejects.total(), 5u);
}

TEST(UdpHapticDevice, TheKernelDropsDatagramsFromAnyOtherAddress) {
  // The socket is connected to the device: another socket's datagrams never reach the queue,
  // so a foreign flood cannot fill it (docs/protocol.md, "Drain policy").
  Bridge b;
  b.connect();
  UdpSocket stranger = UdpSocket::bind("127.0.0.1", 0);
  const std::vector<std::uint8_t> valid = b.sample(100.0, b.device.getSessionId(), 1000);
  for (int k = 0; k < 1000; ++k)
    stranger.sendTo(b.node.getLocalEndpoint(), valid.data(), valid.size());
  b.sendToNode(b.sample(2.0));
  const DeviceReading r = b.cycle();
  EXPECT_TRUE(r.fresh);
  EXPECT_EQ(r.wrench_F_H[0], 2.0);
  const DeviceLinkStats s = b.node.getLinkStats();
  EXPECT_EQ(s.received, 1u);
  EXPECT_EQ(s.rejects.total(), 0u) << "nothing foreign was even queued";
  EXPECT_EQ(s.kernel_drops, 0u);
}

TEST(UdpHapticDevice, OnePollDrainsAFullQueueCountingWhatTheKernelDropped) {
  // A flood from the device's own address (spoofed, or a broken bridge) fills the queue; one
  // poll takes all of it, so the newest valid sample is used; what did not fit was dropped by
  // the kernel and is counted (SO_RXQ_OVFL). Taken plus dropped is exactly what was sent.
  Bridge b;
  b.connect();
  const std::uint64_t session = b.device.getSessionId();
  const std::vector<std::uint8_t> junk = b.sample(50.0, session ^ 1u, 7);
  constexpr int kFlood = 2000;
  for (int k = 0; k < kFlood; ++k) b.sendToNode(junk);
  b.cycle();
  const std::uint64_t taken = b.node.getLinkStats().rejects.get(LinkReject::kWrongSession);
  EXPECT_LT(taken, static_cast<std::uint64_t>(kFlood)) << "the flood did not fill the queue";
  EXPECT_LT(taken, b.node.getDrainBound()) << "the bound is at least the queue's capacity";
  EXPECT_EQ(b.node.getLinkStats().drain_limited, 0u);
  // Junk before and after the bound device's sample: its sample is taken in the same poll.
  for (int k = 0; k < 100; ++k) b.sendToNode(junk);
  b.sendToNode(b.sample(4.0));
  for (int k = 0; k < 100; ++k) b.sendToNode(junk);
  const DeviceReading r = b.cycle();
  EXPECT_TRUE(r.fresh);
  EXPECT_EQ(r.wrench_F_H[0], 4.0);
  // The kernel stamps its drop count on the datagrams queued after the drops.
  const DeviceLinkStats s = b.node.getLinkStats();
  std::cout << "[ measured ] the queue of " << b.node.getLocalEndpoint().toString() << " ("
            << b.node.getDrainBound() << " datagrams drain bound) held " << taken << " of "
            << kFlood << ", the kernel dropped " << s.kernel_drops << "\n";
  EXPECT_EQ(taken + s.kernel_drops, static_cast<std::uint64_t>(kFlood));
  EXPECT_EQ(s.rejects.get(LinkReject::kWrongSession), taken + 200);
  EXPECT_EQ(s.drain_limited, 0u);
}

TEST(UdpHapticDevice, ARestartedDeviceEndsTheSessionAndTheNodeBindsANewOne) {
  Bridge b;
  b.connect();
  b.sendToNode(b.sample(1.0));
  const std::uint64_t first = b.device.getSessionId();
  ASSERT_EQ(b.cycle().session_id, first);  // sends a setpoint of the first session
  // The device process restarts: a new session object that knows nothing.
  b.device = DeviceLinkSession(nullptr);
  b.serveDevice();  // the old session's setpoint: Refuse(unknown session)
  EXPECT_EQ(b.cycle().session_id, 0u) << "the node learns at once that its session is gone";
  b.serveDevice();  // the Hello sent in that cycle: a new Welcome
  b.cycle();        // the new session's first setpoint
  b.serveDevice();
  ASSERT_TRUE(b.device.isBound());
  EXPECT_NE(b.device.getSessionId(), first);
  b.sendToNode(b.sample(2.0));
  const DeviceReading r = b.cycle();
  EXPECT_TRUE(r.fresh);
  EXPECT_EQ(r.session_id, b.device.getSessionId());
  EXPECT_EQ(b.node.getLinkStats().sessions_started, 2u);
  EXPECT_EQ(b.node.getLinkStats().sessions_ended, 1u);
}

TEST(UdpHapticDevice, NoSampleTakenForTheReconnectTimeoutEndsTheSessionAndBindsANewOne) {
  // A bridge that numbers its samples from 1 again within its session: all stale to the node.
  Bridge b;
  b.connect();
  const std::uint64_t first = b.device.getSessionId();
  for (std::uint64_t seq = 1; seq <= 3; ++seq) b.sendToNode(b.sample(1.0));
  ASSERT_EQ(b.cycle().session_id, first);
  b.sendToNode(b.sample(2.0, first, 1));  // sequence reset: stale
  b.now += static_cast<std::int64_t>(NodeLinkConfig{}.reconnect_timeout_s * 1e9);
  EXPECT_EQ(b.cycle().session_id, 0u) << "the node gives the session up";
  EXPECT_EQ(b.node.getLinkStats().reconnects, 1u);
  EXPECT_GE(b.node.getLinkStats().stale, 1u);
  b.serveDevice();  // the Hello from the bound endpoint: a Welcome, not busy
  b.cycle();        // the new session's first setpoint
  b.serveDevice();
  ASSERT_TRUE(b.device.isBound());
  EXPECT_NE(b.device.getSessionId(), first);
  EXPECT_EQ(b.device.getSessionId(), b.node.getSessionId());
  EXPECT_EQ(b.device.getStats().refusals[static_cast<std::size_t>(RefuseReason::kBusy)], 0u);
  b.sendToNode(b.sample(3.0));
  const DeviceReading r = b.cycle();
  EXPECT_TRUE(r.fresh);
  EXPECT_EQ(r.session_id, b.device.getSessionId());
}

TEST(UdpHapticDevice, SendsSetpointsTheDeviceCanDecode) {
  Bridge b;
  b.connect();
  b.command.X_HF_setpoint.translation() << 0.5, -0.1, 0.2;
  b.command.state = NodeState::kRendering;
  b.command.num_joints = 3;
  b.command.q = {0.1, 0.2, 0.3};
  b.command.limit = {0, 1, -1};
  b.cycle();
  b.serveDevice();
  EXPECT_EQ(b.setpoints, 2u);
  EXPECT_EQ(b.setpoint.sequence, 2u);
  EXPECT_EQ(b.setpoint.session, b.device.getSessionId());
  EXPECT_EQ(b.setpoint.node_state, static_cast<std::uint32_t>(NodeState::kRendering));
  EXPECT_EQ(b.setpoint.num_joints, 3);
  EXPECT_EQ(b.setpoint.q[2], 0.3);
  EXPECT_EQ(b.setpoint.limit[2], -1);
  EXPECT_TRUE(
      b.setpoint.X_HF_setpoint.translation().isApprox(b.command.X_HF_setpoint.translation(), 0.0));
  EXPECT_EQ(b.node.getLinkStats().sent, 2u);
  // A sample echoing setpoint 2 gives a round-trip measurement.
  b.sendToNode(b.sample(0.0));
  b.cycle();
  EXPECT_EQ(b.node.getRoundTrip().getCount(), 1u);
}

TEST(UdpHapticDevice, WithAKeyTamperedAndUntaggedDatagramsAreRejected) {
  const PresharedKey key = testKey('7');
  Bridge b(&key, &key);
  b.connect();
  const std::uint64_t session = b.device.getSessionId();
  b.sendToNode(b.sample(1.0));
  ASSERT_TRUE(b.cycle().fresh);
  std::vector<std::uint8_t> tampered = b.sample(2.0);
  tampered[kHeaderSize + 9] ^= 0x01;  // a bit of fx
  b.sendToNode(tampered);
  SensorPacket p;
  p.session = session;
  p.sequence = 100;
  std::array<std::uint8_t, kMaxPacketSize> plain{};
  const std::size_t n = encode(p, plain.data(), plain.size());  // valid, but no tag
  b.sendToNode({plain.begin(), plain.begin() + static_cast<long>(n)});
  const DeviceReading r = b.cycle();
  EXPECT_FALSE(r.fresh);
  EXPECT_EQ(r.wrench_F_H[0], 1.0);
  const DeviceLinkStats s = b.node.getLinkStats();
  EXPECT_EQ(s.rejects.get(LinkReject::kBadTag), 1u);
  EXPECT_EQ(s.rejects.get(LinkReject::kUntagged), 1u);
}

TEST(UdpHapticDevice, AKeyOnTheNodeOnlyNeverBindsAndSaysWhy) {
  const PresharedKey key = testKey('3');
  Bridge b(&key, nullptr);
  b.cycle();  // a tagged Hello
  b.serveDevice();
  b.cycle();
  EXPECT_FALSE(b.node.getLinkSession().isBound());
  EXPECT_EQ(b.node.getLinkStats().refusals[static_cast<std::size_t>(RefuseReason::kTagUnexpected)],
            1u);
}

// What draining a full queue costs the cycle (printed, not asserted: wall-clock), with and
// without a key: the numbers of docs/protocol.md, "Drain policy".
TEST(UdpHapticDevice, MeasuresTheCostOfDrainingAFullQueue) {
  for (const bool keyed : {false, true}) {
    const PresharedKey key = testKey('9');
    Bridge b(keyed ? &key : nullptr, keyed ? &key : nullptr);
    b.connect();
    const std::vector<std::uint8_t> junk = b.sample(50.0, b.device.getSessionId() ^ 1u, 7);
    std::vector<double> poll_us;
    std::uint64_t taken = 0;
    for (int rep = 0; rep < 50; ++rep) {
      for (int k = 0; k < 300; ++k) b.sendToNode(junk);  // more than the queue holds
      Bridge::settle();
      const std::uint64_t before = b.node.getLinkStats().rejects.total();
      const auto t0 = std::chrono::steady_clock::now();
      b.node.poll(b.now, b.reading);
      const auto t1 = std::chrono::steady_clock::now();
      taken += b.node.getLinkStats().rejects.total() - before;
      poll_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    std::sort(poll_us.begin(), poll_us.end());
    const double per_poll = static_cast<double>(taken) / 50.0;
    std::cout << "[ measured ] " << (keyed ? "with" : "without") << " a key: " << per_poll
              << " datagrams of " << junk.size() << " bytes per poll, p50 " << poll_us[25]
              << " us (" << poll_us[25] / per_poll << " us each), max " << poll_us.back()
              << " us\n";
    EXPECT_GT(per_poll, 0.0);
  }
}

class UdpHapticDeviceAllocations : public ::testing::TestWithParam<bool> {};

TEST_P(UdpHapticDeviceAllocations, PollAndSendAllocateNothing) {
  const PresharedKey key = testKey('5');
  const bool keyed = GetParam();
  Bridge b(keyed ? &key : nullptr, keyed ? &key : nullptr);
  b.connect();
  const std::vector<std::uint8_t> junk = b.sample(50.0, b.device.getSessionId() ^ 1u, 7);
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  SensorPacket p;
  const std::uint64_t before = getAllocationCount();
  for (int k = 1; k <= 500; ++k) {
    p.wrench_F_H[0] = k;
    const std::size_t n = b.device.encodeSensor(p, buf.data(), buf.size());
    b.device_socket.sendTo(b.node.getLocalEndpoint(), buf.data(), n);
    b.device_socket.sendTo(b.node.getLocalEndpoint(), junk.data(), junk.size());
    b.node.poll(b.now, b.reading);
    b.node.send(b.now, b.command);
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_GT(b.node.getLinkStats().received, 0u);
  EXPECT_GT(b.node.getLinkStats().rejects.get(LinkReject::kWrongSession), 0u);
}

// With libcrypto's RAND_bytes the first random bytes drawn on a thread created its generator
// (and the first of the process seeded it): the node's first Hello allocated in its real-time
// cycle. Drawn from the kernel (getrandom), a fresh thread's first handshake (Hello, Welcome,
// the first setpoint, the first sample) allocates nothing, neither through operator new nor
// inside libcrypto, with no warm-up.
TEST_P(UdpHapticDeviceAllocations, AFreshThreadsFirstHandshakeAllocatesNothing) {
  ASSERT_TRUE(g_crypto_counting) << "CRYPTO_set_mem_functions came too late";
  const PresharedKey key = testKey('6');
  const bool keyed = GetParam();
  Bridge b(keyed ? &key : nullptr, keyed ? &key : nullptr);
  std::uint64_t allocations = 0, crypto_allocations = 0;
  bool bound = false;
  std::thread realtime([&] {
    const std::uint64_t before = getAllocationCount();
    const std::uint64_t crypto_before = getCryptoAllocationCount();
    b.cycle();        // the Hello: the node's nonce
    b.serveDevice();  // the Welcome: the device's session id, on the same thread
    b.cycle();        // the Welcome taken, the first setpoint sent
    b.serveDevice();
    SensorPacket p;
    std::array<std::uint8_t, kMaxPacketSize> buf{};
    const std::size_t n = b.device.encodeSensor(p, buf.data(), buf.size());
    b.device_socket.sendTo(b.node.getLocalEndpoint(), buf.data(), n);
    b.cycle();
    allocations = getAllocationCount() - before;
    crypto_allocations = getCryptoAllocationCount() - crypto_before;
    bound = b.node.getLinkSession().isBound() && b.device.isBound();
  });
  realtime.join();
  EXPECT_TRUE(bound);
  EXPECT_EQ(b.node.getLinkStats().received, 1u);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(crypto_allocations, 0u);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutAKey, UdpHapticDeviceAllocations, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return std::string(p.param ? "Keyed" : "Plain");
                         });

TEST(UdpHapticDevice, BadAddressesAreNamed) {
  try {
    UdpHapticDevice d("127.0.0.1", 0);  // port 0 cannot be a device's address
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:0"), std::string::npos) << e.what();
  }
  try {
    UdpHapticDevice d("127.0.0.1", 47000, "203.0.113.7", 0);  // not an address of this host
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("203.0.113.7"), std::string::npos);
  }
}

// Issue 14: the node bound 0.0.0.0 by default, so every host on the LAN could reach it
// (haptictwin-node's own default: NodeLoopback.TheNodeBindsLoopbackByDefault).
TEST(UdpHapticDevice, BindsLoopbackUnlessAnAddressIsGiven) {
  const UdpHapticDevice node("127.0.0.1", 47000);
  EXPECT_EQ(node.getLocalEndpoint().address, 0x7F000001u) << node.getLocalEndpoint().toString();
  EXPECT_NE(node.getLocalEndpoint().port, 0u) << "an ephemeral port";
}

TEST(HostPort, ParsesTheOptionFormsAndNamesTheOptionOnErrors) {
  HostPort a = parseHostPort("device", "127.0.0.1:47000");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 47000);
  a = parseHostPort("serve", "[::1]:8080", "0.0.0.0");
  EXPECT_EQ(a.host, "::1");
  EXPECT_EQ(a.port, 8080);
  a = parseHostPort("serve", "0", "0.0.0.0");
  EXPECT_EQ(a.host, "0.0.0.0");
  EXPECT_EQ(a.port, 0);
  for (const char* bad : {"8080", "host:", ":80", "host:80x", "host:70000", "host:-1", ""}) {
    try {
      parseHostPort("listen", bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--listen"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(parseHostPort("serve", "80x", "0.0.0.0"), std::invalid_argument);
}

}  // namespace
}  // namespace haptictwin
