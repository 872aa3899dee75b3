// The node's end of the UDP bridge against a hand-driven device socket: the newest valid sample
// wins, malformed, duplicate, reordered and foreign datagrams are rejected and counted, setpoints
// go out encoded, and polling and sending allocate nothing.
#include <gtest/gtest.h>

#include <array>
#include <thread>

#include "haptictwin/io/host_port.hpp"
#include "haptictwin/node/udp_haptic_device.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

struct Bridge {
  Bridge()
      : device_socket(UdpSocket::bind("127.0.0.1", 0)),
        node("127.0.0.1", device_socket.getLocalPort(), "127.0.0.1", 0) {
    device_socket.setPeer("127.0.0.1", node.getLocalPort());
  }
  void sendSample(std::uint64_t seq, double fx, std::uint64_t echo = 0) {
    SensorPacket p;
    p.sequence = seq;
    p.t_device_ns = static_cast<std::int64_t>(seq) * 1000;
    p.wrench_F_H << fx, 0, 0, 0, 0, 0.5;
    p.X_HF.translation() << 0.3, 0.1, 0.4;
    p.status = SensorPacket::kDeviceReady;
    p.echo_sequence = echo;
    const std::size_t n = encode(p, buf.data(), buf.size());
    ASSERT_TRUE(device_socket.send(buf.data(), n));
  }
  void sendRaw(const std::uint8_t* data, std::size_t n) {
    ASSERT_TRUE(device_socket.send(data, n));
  }
  DeviceReading pollSoon() {
    DeviceReading r;
    // Loopback delivery is immediate in practice; allow the kernel a moment.
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    node.poll(0, r);
    return r;
  }

  UdpSocket device_socket;
  UdpHapticDevice node;
  std::array<std::uint8_t, kMaxPacketSize + 1> buf{};
};

TEST(UdpHapticDevice, TakesTheNewestValidSample) {
  Bridge b;
  b.sendSample(1, 1.0);
  b.sendSample(3, 3.0);
  b.sendSample(2, 2.0);  // overtaken: stale
  b.sendSample(3, 3.0);  // duplicate
  const DeviceReading r = b.pollSoon();
  EXPECT_TRUE(r.fresh);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.wrench_F_H[0], 3.0);
  EXPECT_EQ(r.wrench_F_H[5], 0.5);
  EXPECT_TRUE(r.X_HF.translation().isApprox(Eigen::Vector3d(0.3, 0.1, 0.4), 0.0));
  EXPECT_EQ(r.flags, SensorPacket::kDeviceReady);
  const DeviceLinkStats s = b.node.getLinkStats();
  EXPECT_EQ(s.received, 2u);
  EXPECT_EQ(s.stale, 1u);
  EXPECT_EQ(s.duplicates, 1u);
  EXPECT_EQ(s.lost, 1u);  // sequence 2 was skipped when 3 arrived
  // Nothing new: not fresh, the previous values kept.
  DeviceReading again = r;
  b.node.poll(0, again);
  EXPECT_FALSE(again.fresh);
  EXPECT_EQ(again.wrench_F_H[0], 3.0);
}

TEST(UdpHapticDevice, RejectsMalformedAndForeignDatagramsByReason) {
  Bridge b;
  b.sendSample(1, 1.0);
  ASSERT_TRUE(b.pollSoon().fresh);
  SensorPacket p;
  p.sequence = 2;
  std::array<std::uint8_t, kSensorPacketSize> good{};
  encode(p, good.data(), good.size());
  auto bad = good;
  b.sendRaw(bad.data(), bad.size() - 1);  // wrong size
  bad = good;
  bad[4] = 2;  // version 2
  b.sendRaw(bad.data(), bad.size());
  bad = good;
  for (int i = 24; i < 32; ++i) bad[static_cast<std::size_t>(i)] = 0xFF;  // NaN in fx
  b.sendRaw(bad.data(), bad.size());
  UdpSocket stranger = UdpSocket::bind("127.0.0.1", 0);
  stranger.setPeer("127.0.0.1", b.node.getLocalPort());
  ASSERT_TRUE(stranger.send(good.data(), good.size()));  // valid, but not from the device
  const DeviceReading r = b.pollSoon();
  EXPECT_FALSE(r.fresh);
  const DeviceLinkStats s = b.node.getLinkStats();
  EXPECT_EQ(s.rejected, 3u);
  EXPECT_EQ(s.rejected_by_reason[static_cast<int>(DecodeStatus::kWrongSize)], 1u);
  EXPECT_EQ(s.rejected_by_reason[static_cast<int>(DecodeStatus::kWrongVersion)], 1u);
  EXPECT_EQ(s.rejected_by_reason[static_cast<int>(DecodeStatus::kNotFinite)], 1u);
  EXPECT_EQ(s.foreign, 1u);
  EXPECT_EQ(s.received, 1u);
}

TEST(UdpHapticDevice, SendsSetpointsTheDeviceCanDecode) {
  Bridge b;
  DeviceCommand c;
  c.X_HF_setpoint.translation() << 0.5, -0.1, 0.2;
  c.state = NodeState::kRendering;
  c.num_joints = 3;
  c.q = {0.1, 0.2, 0.3};
  c.limit = {0, 1, -1};
  b.node.send(42, c);
  b.node.send(43, c);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  SetpointPacket got;
  for (std::uint64_t expected = 1; expected <= 2; ++expected) {
    const long n = b.device_socket.receive(b.buf.data(), b.buf.size());
    ASSERT_EQ(n, static_cast<long>(kSetpointPacketSize));
    ASSERT_EQ(decode(b.buf.data(), static_cast<std::size_t>(n), got), DecodeStatus::kOk);
    EXPECT_EQ(got.sequence, expected);
  }
  EXPECT_EQ(got.t_node_ns, 43);
  EXPECT_EQ(got.node_state, static_cast<std::uint32_t>(NodeState::kRendering));
  EXPECT_EQ(got.num_joints, 3);
  EXPECT_EQ(got.q[2], 0.3);
  EXPECT_EQ(got.limit[2], -1);
  EXPECT_TRUE(got.X_HF_setpoint.translation().isApprox(c.X_HF_setpoint.translation(), 0.0));
  EXPECT_EQ(b.node.getLinkStats().sent, 2u);
  // A sample echoing setpoint 2 gives a round-trip measurement.
  b.sendSample(1, 0.0, 2);
  b.pollSoon();
  EXPECT_EQ(b.node.getRoundTrip().getCount(), 1u);
}

TEST(UdpHapticDevice, PollAndSendAllocateNothing) {
  Bridge b;
  DeviceCommand c;
  DeviceReading r;
  const std::uint64_t before = getAllocationCount();
  for (std::uint64_t k = 1; k <= 500; ++k) {
    b.sendSample(k, static_cast<double>(k));
    b.node.poll(0, r);
    b.node.send(0, c);
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_GT(b.node.getLinkStats().received, 0u);
}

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
