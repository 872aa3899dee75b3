// The node <-> device UDP protocol (version 2): byte layout of every packet type, round trips,
// every rejection, the worked example of docs/protocol.md, the sequence filter and the UDP
// socket over loopback. The sessions are in test_link_session.cpp, the tags in
// test_packet_auth.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/udp_socket.hpp"

namespace haptictwin {
namespace {

// Independent little-endian helpers (not the library's) to inspect and poke the bytes.
std::uint64_t readLe(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

double readF64(const std::uint8_t* p) {
  const std::uint64_t u = readLe(p, 8);
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}

void writeLe(std::uint8_t* p, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

void writeF64(std::uint8_t* p, double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, 8);
  writeLe(p, u, 8);
}

bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

Eigen::Isometry3d somePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).matrix();
  X.translation() << 0.1234567890123, -0.5, 1.0 / 3.0;
  return X;
}

SensorPacket someSensorPacket() {
  SensorPacket p;
  p.session = 0x1122334455667788ULL;
  p.sequence = 0x0102030405060708ULL;
  p.t_device_ns = -1234567890123LL;
  p.wrench_F_H << 1.5, -2.25, 3.0e-7, 0.1, -1.0 / 7.0, 42.0;
  p.X_HF = somePose();
  p.status = SensorPacket::kDeviceReady | SensorPacket::kSensorFault;
  p.echo_sequence = 987654321;
  return p;
}

SetpointPacket someSetpointPacket() {
  SetpointPacket p;
  p.session = 0x0A0B0C0D0E0F1011ULL;
  p.sequence = 77;
  p.t_node_ns = 5000000001LL;
  p.X_HF_setpoint = somePose();
  p.node_state = 2;  // rendering
  p.num_joints = 7;
  for (int i = 0; i < 7; ++i) {
    p.q[i] = 0.1 * i - 0.3 + 1e-13;
    p.qd[i] = -0.01 * i * i;
  }
  p.limit[0] = -1;
  p.limit[3] = 1;
  return p;
}

void expectPoseClose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(sameBits(a.translation()[i], b.translation()[i]));
  EXPECT_LT((a.linear() - b.linear()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(a.matrix().row(3), b.matrix().row(3));
}

TEST(Protocol, SizesAndConstants) {
  EXPECT_EQ(kHeaderSize, 24u);
  EXPECT_EQ(kSensorPacketSize, 152u);
  EXPECT_EQ(kSetpointPacketSize, 368u);
  EXPECT_EQ(kHelloPacketSize, 40u);
  EXPECT_EQ(kWelcomePacketSize, 40u);
  EXPECT_EQ(kRefusePacketSize, 48u);
  EXPECT_EQ(kTagSize, 32u);
  EXPECT_EQ(kMaxPacketSize, 400u);
  EXPECT_EQ(kMaxPacketJoints, 16);
  EXPECT_EQ(kProtocolVersion, 2);
  EXPECT_EQ(kMagic, 0x4E575448u);
}

TEST(Protocol, SensorPacketRoundTrip) {
  const SensorPacket in = someSensorPacket();
  std::array<std::uint8_t, 200> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  SensorPacket out;
  ASSERT_EQ(decode(buf.data(), kSensorPacketSize, out), DecodeStatus::kOk);
  EXPECT_EQ(out.session, in.session);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.t_device_ns, in.t_device_ns);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(sameBits(out.wrench_F_H[i], in.wrench_F_H[i])) << i;
  expectPoseClose(out.X_HF, in.X_HF);
  EXPECT_EQ(out.status, in.status);
  EXPECT_EQ(out.echo_sequence, in.echo_sequence);

  // The wire form is stable: re-encoding the decoded packet gives the same bytes, except for
  // last-bit rounding of the quaternion through the rotation matrix.
  std::array<std::uint8_t, kSensorPacketSize> again{};
  ASSERT_EQ(encode(out, again.data(), again.size()), kSensorPacketSize);
  EXPECT_EQ(std::memcmp(buf.data(), again.data(), 104), 0);
  EXPECT_EQ(std::memcmp(buf.data() + 136, again.data() + 136, 16), 0);
  for (std::size_t off = 104; off < 136; off += 8) {
    EXPECT_NEAR(readF64(buf.data() + off), readF64(again.data() + off), 1e-16);
  }
}

TEST(Protocol, AxisAlignedRotationsAreBitExact) {
  // Identity and half turns about x, y, z: exact quaternions and matrices, so encode(decode(b))
  // reproduces b bit for bit.
  const Eigen::Matrix3d rotations[] = {Eigen::Matrix3d::Identity(),
                                       Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(),
                                       Eigen::Vector3d(-1, 1, -1).asDiagonal().toDenseMatrix(),
                                       Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()};
  for (const Eigen::Matrix3d& R : rotations) {
    SensorPacket in = someSensorPacket();
    in.X_HF.linear() = R;
    std::array<std::uint8_t, kSensorPacketSize> a{}, b{};
    ASSERT_EQ(encode(in, a.data(), a.size()), kSensorPacketSize);
    SensorPacket out;
    ASSERT_EQ(decode(a.data(), a.size(), out), DecodeStatus::kOk);
    EXPECT_EQ(out.X_HF.matrix(), in.X_HF.matrix()) << R;
    ASSERT_EQ(encode(out, b.data(), b.size()), kSensorPacketSize);
    EXPECT_EQ(a, b) << R;
  }
}

TEST(Protocol, SetpointPacketRoundTrip) {
  const SetpointPacket in = someSetpointPacket();
  std::array<std::uint8_t, kSetpointPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSetpointPacketSize);
  SetpointPacket out;
  ASSERT_EQ(decode(buf.data(), buf.size(), out), DecodeStatus::kOk);
  EXPECT_EQ(out.session, in.session);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.t_node_ns, in.t_node_ns);
  expectPoseClose(out.X_HF_setpoint, in.X_HF_setpoint);
  EXPECT_EQ(out.node_state, in.node_state);
  EXPECT_EQ(out.num_joints, in.num_joints);
  for (int i = 0; i < kMaxPacketJoints; ++i) {
    EXPECT_TRUE(sameBits(out.q[i], in.q[i])) << i;
    EXPECT_TRUE(sameBits(out.qd[i], in.qd[i])) << i;
    EXPECT_EQ(out.limit[i], in.limit[i]) << i;
  }
}

TEST(Protocol, SetpointUnusedJointEntriesAreSentAsZero) {
  SetpointPacket in = someSetpointPacket();
  in.num_joints = 2;  // entries 2.. hold garbage that must not go on the wire
  std::array<std::uint8_t, kSetpointPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSetpointPacketSize);
  SetpointPacket out;
  ASSERT_EQ(decode(buf.data(), buf.size(), out), DecodeStatus::kOk);
  EXPECT_EQ(out.num_joints, 2);
  EXPECT_TRUE(sameBits(out.q[1], in.q[1]));
  for (int i = 2; i < kMaxPacketJoints; ++i) {
    EXPECT_TRUE(sameBits(out.q[i], 0.0)) << i;
    EXPECT_TRUE(sameBits(out.qd[i], 0.0)) << i;
    EXPECT_EQ(out.limit[i], 0) << i;
  }
}

TEST(Protocol, SetpointUnusedJointEntriesAreDecodedAsZero) {
  // A sender that leaves values in the entries >= num_joints (fuzz_protocol's finding): they are
  // finite and in range, so the packet is accepted, but decode() reads only num_joints entries:
  // the decoded packet is the one encode() would send.
  SetpointPacket in = someSetpointPacket();
  std::array<std::uint8_t, kSetpointPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSetpointPacketSize);
  writeLe(buf.data() + 92, 2, 4);  // num_joints = 2; entries 2..6 keep their values
  ASSERT_NE(readF64(buf.data() + 96 + 8 * 5), 0.0);
  ASSERT_NE(readF64(buf.data() + 224 + 8 * 3), 0.0);
  ASSERT_NE(buf[352 + 3], 0);
  SetpointPacket out;
  ASSERT_EQ(decode(buf.data(), buf.size(), out), DecodeStatus::kOk);
  ASSERT_EQ(out.num_joints, 2);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(sameBits(out.q[i], in.q[i])) << i;
  for (int i = 2; i < kMaxPacketJoints; ++i) {
    EXPECT_TRUE(sameBits(out.q[i], 0.0)) << i << ": " << out.q[i];
    EXPECT_TRUE(sameBits(out.qd[i], 0.0)) << i << ": " << out.qd[i];
    EXPECT_EQ(out.limit[i], 0) << i;
  }
}

TEST(Protocol, EncodeRejectsSmallBufferAndBadJointCount) {
  std::array<std::uint8_t, kSetpointPacketSize> buf{};
  EXPECT_EQ(encode(someSensorPacket(), buf.data(), kSensorPacketSize - 1), 0u);
  EXPECT_EQ(encode(someSetpointPacket(), buf.data(), kSetpointPacketSize - 1), 0u);
  SetpointPacket bad = someSetpointPacket();
  bad.num_joints = 17;
  EXPECT_EQ(encode(bad, buf.data(), buf.size()), 0u);
  bad.num_joints = -1;
  EXPECT_EQ(encode(bad, buf.data(), buf.size()), 0u);
  EXPECT_EQ(encode(HelloPacket{}, buf.data(), kHelloPacketSize - 1), 0u);
  EXPECT_EQ(encode(WelcomePacket{}, buf.data(), kWelcomePacketSize - 1), 0u);
  EXPECT_EQ(encode(RefusePacket{}, buf.data(), kRefusePacketSize - 1), 0u);
  EXPECT_EQ(encode(RefusePacket{}, nullptr, kRefusePacketSize), 0u);
}

TEST(Protocol, SensorByteLayout) {
  SensorPacket in = someSensorPacket();
  in.X_HF = Eigen::Isometry3d::Identity();
  in.X_HF.translation() << 0.25, -4.0, 8.5;
  std::array<std::uint8_t, kSensorPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  EXPECT_EQ(std::memcmp(buf.data(), "HTWN", 4), 0);
  EXPECT_EQ(buf[4], 2);  // version 2, little-endian u16
  EXPECT_EQ(buf[5], 0);
  EXPECT_EQ(buf[6], 1);  // type 1
  EXPECT_EQ(buf[7], 0);  // flags: no tag
  EXPECT_EQ(readLe(buf.data() + 8, 8), 0x1122334455667788u);
  const std::array<std::uint8_t, 8> seq = {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  EXPECT_EQ(std::memcmp(buf.data() + 16, seq.data(), 8), 0);
  EXPECT_EQ(static_cast<std::int64_t>(readLe(buf.data() + 24, 8)), in.t_device_ns);
  // force x = 1.5 = 0x3FF8000000000000 at offset 32.
  const std::array<std::uint8_t, 8> f64_1_5 = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  EXPECT_EQ(std::memcmp(buf.data() + 32, f64_1_5.data(), 8), 0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(readF64(buf.data() + 32 + 8 * i), in.wrench_F_H[i]);
  EXPECT_EQ(readF64(buf.data() + 80), 0.25);
  EXPECT_EQ(readF64(buf.data() + 88), -4.0);
  EXPECT_EQ(readF64(buf.data() + 96), 8.5);
  EXPECT_EQ(readF64(buf.data() + 104), 1.0);  // w
  EXPECT_EQ(readF64(buf.data() + 112), 0.0);
  EXPECT_EQ(readF64(buf.data() + 120), 0.0);
  EXPECT_EQ(readF64(buf.data() + 128), 0.0);
  EXPECT_EQ(readLe(buf.data() + 136, 4), 5u);  // kDeviceReady | kSensorFault
  EXPECT_EQ(readLe(buf.data() + 140, 4), 0u);  // reserved
  EXPECT_EQ(readLe(buf.data() + 144, 8), 987654321u);
}

TEST(Protocol, SensorQuaternionOrderAndSign) {
  SensorPacket in = someSensorPacket();
  // 90 degrees about x: q = (cos 45, sin 45, 0, 0).
  in.X_HF.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  std::array<std::uint8_t, kSensorPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  EXPECT_NEAR(readF64(buf.data() + 104), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(readF64(buf.data() + 112), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(readF64(buf.data() + 120), 0.0, 1e-15);
  EXPECT_NEAR(readF64(buf.data() + 128), 0.0, 1e-15);
  // 270 degrees about z gives w < 0 from some conversions; the wire form has w >= 0.
  in.X_HF.linear() = Eigen::AngleAxisd(1.5 * M_PI, Eigen::Vector3d::UnitZ()).matrix();
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  EXPECT_GE(readF64(buf.data() + 104), 0.0);
}

TEST(Protocol, SetpointByteLayout) {
  SetpointPacket in = someSetpointPacket();
  in.X_HF_setpoint = Eigen::Isometry3d::Identity();
  in.X_HF_setpoint.translation() << 0.5, 0.0, -1.5;
  in.q[6] = 1.5;
  std::array<std::uint8_t, kSetpointPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSetpointPacketSize);
  EXPECT_EQ(std::memcmp(buf.data(), "HTWN", 4), 0);
  EXPECT_EQ(readLe(buf.data() + 4, 2), 2u);
  EXPECT_EQ(buf[6], 2u);
  EXPECT_EQ(buf[7], 0u);
  EXPECT_EQ(readLe(buf.data() + 8, 8), 0x0A0B0C0D0E0F1011u);
  EXPECT_EQ(readLe(buf.data() + 16, 8), 77u);
  EXPECT_EQ(static_cast<std::int64_t>(readLe(buf.data() + 24, 8)), in.t_node_ns);
  EXPECT_EQ(readF64(buf.data() + 32), 0.5);
  EXPECT_EQ(readF64(buf.data() + 48), -1.5);
  EXPECT_EQ(readF64(buf.data() + 56), 1.0);   // w
  EXPECT_EQ(readLe(buf.data() + 88, 4), 2u);  // rendering
  EXPECT_EQ(readLe(buf.data() + 92, 4), 7u);
  const std::array<std::uint8_t, 8> f64_1_5 = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  EXPECT_EQ(std::memcmp(buf.data() + 96 + 8 * 6, f64_1_5.data(), 8), 0);  // q[6]
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(readF64(buf.data() + 96 + 8 * i), i < 7 ? in.q[i] : 0.0) << i;
    EXPECT_EQ(readF64(buf.data() + 224 + 8 * i), i < 7 ? in.qd[i] : 0.0) << i;
  }
  EXPECT_EQ(buf[352], 0xFF);  // limit[0] = -1
  EXPECT_EQ(buf[355], 1);     // limit[3] = +1
  EXPECT_EQ(buf[353], 0);
}

TEST(Protocol, HandshakeByteLayoutsAndRoundTrips) {
  Nonce a{}, b{};
  for (std::size_t i = 0; i < kNonceSize; ++i) {
    a[i] = static_cast<std::uint8_t>(0xA0 + i);
    b[i] = static_cast<std::uint8_t>(0x10 + i);
  }
  std::array<std::uint8_t, kMaxPacketSize> buf{};

  HelloPacket hello;
  hello.sequence = 3;
  hello.node_nonce = a;
  ASSERT_EQ(encode(hello, buf.data(), buf.size()), kHelloPacketSize);
  EXPECT_EQ(buf[6], 3u);
  EXPECT_EQ(readLe(buf.data() + 8, 8), 0u);  // no session yet
  EXPECT_EQ(readLe(buf.data() + 16, 8), 3u);
  EXPECT_EQ(std::memcmp(buf.data() + 24, a.data(), kNonceSize), 0);
  HelloPacket hello_out;
  ASSERT_EQ(decode(buf.data(), kHelloPacketSize, hello_out), DecodeStatus::kOk);
  EXPECT_EQ(hello_out.sequence, 3u);
  EXPECT_EQ(hello_out.node_nonce, a);

  WelcomePacket welcome;
  welcome.session = 0xFEDCBA9876543210ULL;
  welcome.sequence = 9;
  welcome.node_nonce = a;
  ASSERT_EQ(encode(welcome, buf.data(), buf.size()), kWelcomePacketSize);
  EXPECT_EQ(buf[6], 4u);
  EXPECT_EQ(readLe(buf.data() + 8, 8), 0xFEDCBA9876543210u);
  EXPECT_EQ(std::memcmp(buf.data() + 24, a.data(), kNonceSize), 0);
  WelcomePacket welcome_out;
  ASSERT_EQ(decode(buf.data(), kWelcomePacketSize, welcome_out), DecodeStatus::kOk);
  EXPECT_EQ(welcome_out.session, welcome.session);
  EXPECT_EQ(welcome_out.sequence, 9u);
  EXPECT_EQ(welcome_out.node_nonce, a);

  RefusePacket refuse;
  refuse.session = 0x55;
  refuse.sequence = 10;
  refuse.reason = RefuseReason::kUnknownSession;
  refuse.echo_nonce = b;
  ASSERT_EQ(encode(refuse, buf.data(), buf.size()), kRefusePacketSize);
  EXPECT_EQ(buf[6], 5u);
  EXPECT_EQ(readLe(buf.data() + 8, 8), 0x55u);
  EXPECT_EQ(readLe(buf.data() + 24, 4), 2u);
  EXPECT_EQ(readLe(buf.data() + 28, 4), 0u);  // reserved
  EXPECT_EQ(std::memcmp(buf.data() + 32, b.data(), kNonceSize), 0);
  RefusePacket refuse_out;
  ASSERT_EQ(decode(buf.data(), kRefusePacketSize, refuse_out), DecodeStatus::kOk);
  EXPECT_EQ(refuse_out.session, 0x55u);
  EXPECT_EQ(refuse_out.reason, RefuseReason::kUnknownSession);
  EXPECT_EQ(refuse_out.echo_nonce, b);
  // A busy refusal has no session: 0 is valid in a Refuse.
  refuse.session = 0;
  refuse.reason = RefuseReason::kBusy;
  ASSERT_EQ(encode(refuse, buf.data(), buf.size()), kRefusePacketSize);
  ASSERT_EQ(decode(buf.data(), kRefusePacketSize, refuse_out), DecodeStatus::kOk);
  EXPECT_EQ(refuse_out.reason, RefuseReason::kBusy);
}

TEST(Protocol, HandshakeDecodeRejections) {
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  HelloPacket hello;
  hello.sequence = 1;
  ASSERT_EQ(encode(hello, buf.data(), buf.size()), kHelloPacketSize);
  HelloPacket h;
  writeLe(buf.data() + 8, 7, 8);  // a Hello with a session
  EXPECT_EQ(decode(buf.data(), kHelloPacketSize, h), DecodeStatus::kBadSession);
  writeLe(buf.data() + 8, 0, 8);
  writeLe(buf.data() + 16, 0, 8);
  EXPECT_EQ(decode(buf.data(), kHelloPacketSize, h), DecodeStatus::kZeroSequence);

  WelcomePacket welcome;
  welcome.sequence = 1;  // session 0: not a session
  ASSERT_EQ(encode(welcome, buf.data(), buf.size()), kWelcomePacketSize);
  WelcomePacket w;
  EXPECT_EQ(decode(buf.data(), kWelcomePacketSize, w), DecodeStatus::kBadSession);
  EXPECT_EQ(decode(buf.data(), kWelcomePacketSize, h), DecodeStatus::kWrongType);

  RefusePacket refuse;
  refuse.sequence = 1;
  refuse.reason = RefuseReason::kBusy;
  ASSERT_EQ(encode(refuse, buf.data(), buf.size()), kRefusePacketSize);
  RefusePacket r;
  ASSERT_EQ(decode(buf.data(), kRefusePacketSize, r), DecodeStatus::kOk);
  for (std::uint32_t reason : {0u, kMaxRefuseReason + 1, 0xFFFFFFFFu}) {
    writeLe(buf.data() + 24, reason, 4);
    EXPECT_EQ(decode(buf.data(), kRefusePacketSize, r), DecodeStatus::kBadReason) << reason;
  }
}

TEST(Protocol, PeekType) {
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  encode(someSensorPacket(), buf.data(), buf.size());
  EXPECT_EQ(peekType(buf.data(), kSensorPacketSize), PacketType::kSensor);
  encode(someSetpointPacket(), buf.data(), buf.size());
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kSetpoint);
  EXPECT_EQ(peekType(buf.data(), kHeaderSize - 1), PacketType::kUnknown);
  buf[6] = 6;
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kUnknown);
  buf[6] = 2;
  buf[4] = 3;
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kUnknown);
  buf[4] = 2;
  buf[0] = 'X';
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kUnknown);
  EXPECT_EQ(peekType(nullptr, 100), PacketType::kUnknown);
}

TEST(Protocol, PeekHeaderChecksFlagsAndTheTaggedLength) {
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  ASSERT_EQ(encode(someSensorPacket(), buf.data(), buf.size()), kSensorPacketSize);
  PacketHeader h;
  ASSERT_EQ(peekHeader(buf.data(), kSensorPacketSize, h), DecodeStatus::kOk);
  EXPECT_EQ(h.type, PacketType::kSensor);
  EXPECT_EQ(h.flags, 0u);
  EXPECT_EQ(h.session, 0x1122334455667788u);
  EXPECT_EQ(h.sequence, 0x0102030405060708u);
  // Untagged packet with tag bytes after it, or the flag without them: wrong size.
  EXPECT_EQ(peekHeader(buf.data(), kSensorPacketSize + kTagSize, h), DecodeStatus::kWrongSize);
  buf[7] = kFlagTagged;
  EXPECT_EQ(peekHeader(buf.data(), kSensorPacketSize, h), DecodeStatus::kWrongSize);
  ASSERT_EQ(peekHeader(buf.data(), kSensorPacketSize + kTagSize, h), DecodeStatus::kOk);
  EXPECT_EQ(h.flags, kFlagTagged);
  SensorPacket out;  // decode() takes the tagged length too (the tag is checked elsewhere)
  EXPECT_EQ(decode(buf.data(), kSensorPacketSize + kTagSize, out), DecodeStatus::kOk);
  for (int bit = 1; bit < 8; ++bit) {
    buf[7] = static_cast<std::uint8_t>(1u << bit);
    EXPECT_EQ(peekHeader(buf.data(), kSensorPacketSize, h), DecodeStatus::kBadFlags) << bit;
  }
}

TEST(Protocol, AVersion1DatagramIsRefusedAsVersion1) {
  // The v1 worked example's header (docs/protocol.md of version 1): 16 bytes, version 1.
  const std::array<std::uint8_t, 16> v1 = {0x48, 0x54, 0x57, 0x4E, 0x01, 0x00, 0x01, 0x00,
                                           0x02, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  std::array<std::uint8_t, 144> sensor_v1{};
  std::memcpy(sensor_v1.data(), v1.data(), v1.size());
  std::array<std::uint8_t, 360> setpoint_v1{};
  std::memcpy(setpoint_v1.data(), v1.data(), v1.size());
  setpoint_v1[6] = 2;
  SensorPacket s;
  SetpointPacket p;
  PacketHeader h;
  EXPECT_EQ(decode(sensor_v1.data(), sensor_v1.size(), s), DecodeStatus::kVersion1);
  EXPECT_EQ(decode(setpoint_v1.data(), setpoint_v1.size(), p), DecodeStatus::kVersion1);
  EXPECT_EQ(peekHeader(v1.data(), 6, h), DecodeStatus::kVersion1);  // magic and version suffice
  EXPECT_EQ(peekHeader(v1.data(), 5, h), DecodeStatus::kWrongSize);
  EXPECT_STREQ(kVersion1Message,
               "protocol version 1 peer: this node speaks version 2 "
               "(docs/protocol.md#versioning)");
}

TEST(Protocol, ToStringCoversEveryStatusAndReason) {
  for (std::size_t s = 0; s < kNumDecodeStatuses; ++s) {
    const std::string text = toString(static_cast<DecodeStatus>(s));
    EXPECT_FALSE(text.empty());
    EXPECT_NE(text, "unknown decode status") << s;
  }
  EXPECT_STREQ(toString(static_cast<DecodeStatus>(kNumDecodeStatuses)), "unknown decode status");
  EXPECT_STREQ(toString(DecodeStatus::kOk), "ok");
  EXPECT_STREQ(toString(DecodeStatus::kWrongSize), "wrong size");
  for (std::uint32_t r = 0; r <= kMaxRefuseReason; ++r) {
    EXPECT_STRNE(toString(static_cast<RefuseReason>(r)), "unknown refuse reason") << r;
  }
  EXPECT_STREQ(toString(static_cast<RefuseReason>(kMaxRefuseReason + 1)), "unknown refuse reason");
}

// docs/protocol.md, "Worked example": the same packet, the same bytes (computed there
// independently with Python's struct and hmac), and its tag under the example key.
TEST(Protocol, TheWorkedExampleOfTheDocs) {
  SensorPacket p;
  p.session = 0x0123456789ABCDEF;
  p.sequence = 258;
  p.t_device_ns = 1'000'000'000;
  p.wrench_F_H << 1.5, 0, -9.81, 0, 0, 0;
  p.X_HF.translation() << 0.5, 0, 0.25;
  p.status = SensorPacket::kDeviceReady;
  p.echo_sequence = 257;
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t n = encode(p, buf.data(), buf.size());
  ASSERT_EQ(n, 152u);
  PacketAuthenticator auth(PresharedKey::fromHex(
      "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f", "example key"));
  ASSERT_EQ(auth.seal(buf.data(), n, buf.size()), 184u);
  const std::uint8_t expected[184] = {
      0x48, 0x54, 0x57, 0x4E, 0x02, 0x00, 0x01, 0x01,  // magic, version 2, type 1, flags 1
      0xEF, 0xCD, 0xAB, 0x89, 0x67, 0x45, 0x23, 0x01,  // session
      0x02, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // sequence 258
      0x00, 0xCA, 0x9A, 0x3B, 0x00, 0x00, 0x00, 0x00,  // t_device_ns
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F,  // fx = 1.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // fy
      0x1F, 0x85, 0xEB, 0x51, 0xB8, 0x9E, 0x23, 0xC0,  // fz = -9.81
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // mx
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // my
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // mz
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // x = 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // y
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // z = 0.25
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // qw = 1
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // qx
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // qy
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // qz
      0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // status, reserved
      0x01, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // echo_sequence 257
      0xED, 0x63, 0x62, 0xBD, 0x62, 0xEE, 0x3D, 0x83,  // tag
      0x3C, 0xBF, 0xE4, 0xCA, 0xA1, 0x1B, 0xC6, 0x3F,  //
      0x37, 0xDA, 0xD5, 0xA9, 0x7D, 0xFC, 0x37, 0x62,  //
      0xDD, 0xF5, 0xE6, 0x9D, 0x37, 0x03, 0xEF, 0x47,  //
  };
  for (std::size_t i = 0; i < sizeof expected; ++i) {
    EXPECT_EQ(int{buf[i]}, int{expected[i]}) << "byte " << i;
  }
}

// Decodes buf[0, len) as a SensorPacket and checks that the output is untouched on failure.
DecodeStatus decodeSensor(const std::uint8_t* buf, std::size_t len) {
  SensorPacket out;
  out.sequence = 12345;
  const DecodeStatus status = decode(buf, len, out);
  if (status != DecodeStatus::kOk) {
    EXPECT_EQ(out.sequence, 12345u) << "output modified";
  }
  return status;
}

DecodeStatus decodeSetpoint(const std::uint8_t* buf, std::size_t len) {
  SetpointPacket out;
  out.sequence = 12345;
  out.num_joints = 3;
  const DecodeStatus status = decode(buf, len, out);
  if (status != DecodeStatus::kOk) {
    EXPECT_EQ(out.sequence, 12345u) << "output modified";
    EXPECT_EQ(out.num_joints, 3) << "output modified";
  }
  return status;
}

TEST(Protocol, SensorDecodeRejections) {
  std::array<std::uint8_t, kSensorPacketSize + 1> good{};
  ASSERT_EQ(encode(someSensorPacket(), good.data(), good.size()), kSensorPacketSize);
  ASSERT_EQ(decodeSensor(good.data(), kSensorPacketSize), DecodeStatus::kOk);

  EXPECT_EQ(decodeSensor(good.data(), kSensorPacketSize - 1), DecodeStatus::kWrongSize);
  EXPECT_EQ(decodeSensor(good.data(), kSensorPacketSize + 1), DecodeStatus::kWrongSize);
  EXPECT_EQ(decodeSensor(good.data(), 0), DecodeStatus::kWrongSize);
  EXPECT_EQ(decodeSensor(good.data(), kHeaderSize - 1), DecodeStatus::kWrongSize);
  EXPECT_EQ(decodeSensor(nullptr, kSensorPacketSize), DecodeStatus::kWrongSize);

  auto bad = good;
  bad[3] = 'X';
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kBadMagic);
  bad = good;
  bad[4] = 3;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongVersion);
  bad = good;
  bad[5] = 1;  // version 258
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongVersion);
  bad = good;
  bad[4] = 1;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kVersion1);
  bad = good;
  bad[6] = 2;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongSize);
  bad[6] = 0;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongType);
  bad[6] = 6;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongType);
  bad = good;
  writeLe(bad.data() + 8, 0, 8);
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kBadSession);
  bad = good;
  writeLe(bad.data() + 16, 0, 8);
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kZeroSequence);

  // Every f64 (wrench 32.., position 80.., quaternion 104..) with NaN, +Inf and -Inf.
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  for (std::size_t off = 32; off < 136; off += 8) {
    for (double v : specials) {
      bad = good;
      writeF64(bad.data() + off, v);
      EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kNotFinite)
          << "offset " << off << " value " << v;
    }
  }

  bad = good;
  writeF64(bad.data() + 104, readF64(good.data() + 104) * (1.0 + 1e-5));
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kBadQuaternion);
  for (std::size_t off = 104; off < 136; off += 8) writeF64(bad.data() + off, 0.0);
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kBadQuaternion);
}

TEST(Protocol, SensorDecodeNormalisesSlightlyOffQuaternion) {
  std::array<std::uint8_t, kSensorPacketSize> buf{};
  SensorPacket in = someSensorPacket();
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  for (std::size_t off = 104; off < 136; off += 8) {
    writeF64(buf.data() + off, readF64(buf.data() + off) * (1.0 + 5e-7));
  }
  SensorPacket out;
  ASSERT_EQ(decode(buf.data(), buf.size(), out), DecodeStatus::kOk);
  const Eigen::Matrix3d R = out.X_HF.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((R - in.X_HF.linear()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Protocol, SetpointDecodeRejections) {
  std::array<std::uint8_t, kSetpointPacketSize + 1> good{};
  ASSERT_EQ(encode(someSetpointPacket(), good.data(), good.size()), kSetpointPacketSize);
  ASSERT_EQ(decodeSetpoint(good.data(), kSetpointPacketSize), DecodeStatus::kOk);

  EXPECT_EQ(decodeSetpoint(good.data(), kSetpointPacketSize - 1), DecodeStatus::kWrongSize);
  EXPECT_EQ(decodeSetpoint(good.data(), kSetpointPacketSize + 1), DecodeStatus::kWrongSize);
  EXPECT_EQ(decodeSetpoint(good.data(), kSensorPacketSize), DecodeStatus::kWrongSize);

  auto bad = good;
  bad[0] = 'h';
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadMagic);
  bad = good;
  bad[4] = 3;
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kWrongVersion);
  bad = good;
  bad[6] = 1;
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kWrongSize);
  bad[6] = 3;
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kWrongSize);

  // A sensor packet handed to the setpoint decoder (and vice versa) is the wrong type.
  std::array<std::uint8_t, kSensorPacketSize> sensor{};
  encode(someSensorPacket(), sensor.data(), sensor.size());
  EXPECT_EQ(decodeSetpoint(sensor.data(), sensor.size()), DecodeStatus::kWrongType);
  EXPECT_EQ(decodeSensor(good.data(), kSetpointPacketSize), DecodeStatus::kWrongType);

  // Every f64: position 32.., quaternion 56.., q 96.., qd 224.. up to 352.
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  std::vector<std::size_t> offsets;
  for (std::size_t off = 32; off < 88; off += 8) offsets.push_back(off);
  for (std::size_t off = 96; off < 352; off += 8) offsets.push_back(off);
  ASSERT_EQ(offsets.size(), 7u + 32u);
  for (std::size_t off : offsets) {
    for (double v : specials) {
      bad = good;
      writeF64(bad.data() + off, v);
      EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kNotFinite)
          << "offset " << off << " value " << v;
    }
  }

  bad = good;
  writeF64(bad.data() + 64, readF64(good.data() + 64) + 1e-5);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadQuaternion);

  bad = good;
  writeLe(bad.data() + 92, 17, 4);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadJointCount);
  writeLe(bad.data() + 92, 0xFFFFFFFFu, 4);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadJointCount);
  writeLe(bad.data() + 92, 16, 4);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kOk);

  for (std::size_t i : {std::size_t{0}, std::size_t{15}}) {
    for (std::uint8_t v : {std::uint8_t{2}, std::uint8_t{0xFE}, std::uint8_t{0x80}}) {
      bad = good;
      bad[352 + i] = v;
      EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadLimitValue)
          << "limit " << i << " byte " << int{v};
    }
  }
}

TEST(SequenceFilter, InOrderDuplicatesReorderingAndGaps) {
  SequenceFilter f;
  EXPECT_EQ(f.getLastSequence(), 0u);
  EXPECT_TRUE(f.accept(1));
  EXPECT_TRUE(f.accept(2));
  EXPECT_FALSE(f.accept(2));  // duplicate
  EXPECT_TRUE(f.accept(3));
  EXPECT_TRUE(f.accept(5));   // 4 skipped
  EXPECT_FALSE(f.accept(4));  // 4 arrives late: stale
  EXPECT_FALSE(f.accept(5));  // duplicate
  EXPECT_TRUE(f.accept(9));   // 6, 7, 8 skipped
  EXPECT_FALSE(f.accept(7));
  EXPECT_FALSE(f.accept(0));  // never valid
  EXPECT_TRUE(f.accept(10));
  EXPECT_EQ(f.getLastSequence(), 10u);
  EXPECT_EQ(f.getNumAccepted(), 6u);
  EXPECT_EQ(f.getNumDuplicates(), 2u);
  EXPECT_EQ(f.getNumStale(), 2u);
  EXPECT_EQ(f.getNumInvalid(), 1u);
  EXPECT_EQ(f.getNumGaps(), 2u);
  EXPECT_EQ(f.getNumLost(), 4u);
}

TEST(SequenceFilter, TheFirstPacketOfASessionCountsWhatWentBeforeItAsLost) {
  SequenceFilter f;
  EXPECT_TRUE(f.accept(5));  // a session starts at 1: 1..4 were lost
  EXPECT_EQ(f.getNumLost(), 4u);
  EXPECT_EQ(f.getNumGaps(), 1u);
  EXPECT_TRUE(f.accept(6));
}

TEST(SequenceFilter, NoRestartRuleAPacketFarBehindIsStale) {
  // Version 1 took a packet more than 64 below the last one as a sender restart and accepted
  // it: a replay of an old capture passed. In version 2 a restart is a new session.
  SequenceFilter f;
  for (std::uint64_t s = 1; s <= 1000; ++s) ASSERT_TRUE(f.accept(s));
  EXPECT_FALSE(f.accept(1));
  EXPECT_FALSE(f.accept(1000 - 65));
  EXPECT_FALSE(f.accept(1000 - 64));
  EXPECT_EQ(f.getNumStale(), 3u);
  EXPECT_EQ(f.getLastSequence(), 1000u);
}

TEST(SequenceFilter, ResetForgetsTheSender) {
  SequenceFilter f;
  for (std::uint64_t s = 1; s <= 10; ++s) ASSERT_TRUE(f.accept(s));
  EXPECT_FALSE(f.accept(3));
  f.reset();
  EXPECT_EQ(f.getLastSequence(), 0u);
  EXPECT_EQ(f.getNumAccepted(), 0u);
  EXPECT_EQ(f.getNumStale(), 0u);
  EXPECT_TRUE(f.accept(1));
  EXPECT_TRUE(f.accept(2));
  EXPECT_EQ(f.getNumLost(), 0u);
}

TEST(UdpSocket, LoopbackSendReceive) {
  UdpSocket node = UdpSocket::bind("127.0.0.1", 0);
  UdpSocket device = UdpSocket::bind("127.0.0.1", 0);
  ASSERT_TRUE(node.isOpen());
  ASSERT_NE(node.getLocalPort(), 0);
  ASSERT_NE(device.getLocalPort(), 0);
  ASSERT_NE(node.getLocalPort(), device.getLocalPort());

  std::array<std::uint8_t, kMaxPacketSize> buf{};
  EXPECT_EQ(device.receive(buf.data(), buf.size()), -1);  // nothing pending
  EXPECT_FALSE(device.waitReadable(0.0));
  EXPECT_FALSE(node.hasPeer());
  EXPECT_FALSE(node.send(buf.data(), 10));  // no peer
  EXPECT_EQ(node.getNumSendErrors(), 1u);

  node.setPeer("127.0.0.1", device.getLocalPort());
  ASSERT_TRUE(node.hasPeer());
  EXPECT_EQ(node.getPeer().toString(), "127.0.0.1:" + std::to_string(device.getLocalPort()));
  std::array<std::uint8_t, kSetpointPacketSize> out{};
  SetpointPacket setpoint = someSetpointPacket();
  for (std::uint64_t s = 1; s <= 3; ++s) {
    setpoint.sequence = s;
    ASSERT_EQ(encode(setpoint, out.data(), out.size()), kSetpointPacketSize);
    ASSERT_TRUE(node.send(out.data(), out.size()));
  }
  ASSERT_TRUE(device.waitReadable(1.0));
  for (std::uint64_t s = 1; s <= 3; ++s) {
    UdpEndpoint from;
    const long n = device.receive(buf.data(), buf.size(), &from);
    ASSERT_EQ(n, static_cast<long>(kSetpointPacketSize));
    EXPECT_EQ(from.address, 0x7F000001u);
    EXPECT_EQ(from.port, node.getLocalPort());
    SetpointPacket got;
    ASSERT_EQ(decode(buf.data(), static_cast<std::size_t>(n), got), DecodeStatus::kOk);
    EXPECT_EQ(got.sequence, s);
  }
  EXPECT_EQ(device.receive(buf.data(), buf.size()), -1);
  EXPECT_EQ(device.getNumReceiveErrors(), 0u);
}

TEST(UdpSocket, OversizeDatagramReportsItsTrueSize) {
  UdpSocket a = UdpSocket::bind("127.0.0.1", 0);
  UdpSocket b = UdpSocket::bind("127.0.0.1", 0);
  a.setPeer("127.0.0.1", b.getLocalPort());
  std::vector<std::uint8_t> big(kMaxPacketSize + 100, 0);
  encode(someSetpointPacket(), big.data(), big.size());  // a valid header, then junk
  ASSERT_TRUE(a.send(big.data(), big.size()));
  ASSERT_TRUE(b.waitReadable(1.0));
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const long n = b.receive(buf.data(), buf.size());
  EXPECT_EQ(n, static_cast<long>(big.size()));
  EXPECT_EQ(b.getNumTruncated(), 1u);
  SetpointPacket got;
  EXPECT_EQ(decode(buf.data(), static_cast<std::size_t>(n), got), DecodeStatus::kWrongSize);
  EXPECT_EQ(b.receive(buf.data(), buf.size()), -1);  // the truncated datagram is consumed
}

TEST(UdpSocket, LearnPeerAnswersTheSender) {
  UdpSocket node = UdpSocket::bind("127.0.0.1", 0);
  UdpSocket device = UdpSocket::bind("127.0.0.1", 0);
  device.setLearnPeer(true);
  EXPECT_FALSE(device.hasPeer());

  node.setPeer(UdpSocket::resolve("localhost", device.getLocalPort()));
  std::array<std::uint8_t, kSetpointPacketSize> out{};
  encode(someSetpointPacket(), out.data(), out.size());
  ASSERT_TRUE(node.send(out.data(), out.size()));
  ASSERT_TRUE(device.waitReadable(1.0));
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  ASSERT_EQ(device.receive(buf.data(), buf.size()), static_cast<long>(kSetpointPacketSize));
  ASSERT_TRUE(device.hasPeer());
  EXPECT_EQ(device.getPeer().port, node.getLocalPort());

  SensorPacket sensor = someSensorPacket();
  sensor.sequence = 1;
  sensor.echo_sequence = 77;
  std::array<std::uint8_t, kSensorPacketSize> reply{};
  encode(sensor, reply.data(), reply.size());
  ASSERT_TRUE(device.send(reply.data(), reply.size()));
  ASSERT_TRUE(node.waitReadable(1.0));
  const long n = node.receive(buf.data(), buf.size());
  ASSERT_EQ(n, static_cast<long>(kSensorPacketSize));
  SensorPacket got;
  ASSERT_EQ(decode(buf.data(), static_cast<std::size_t>(n), got), DecodeStatus::kOk);
  EXPECT_EQ(got.echo_sequence, 77u);

  // A third sender takes over the peer.
  UdpSocket other = UdpSocket::bind("127.0.0.1", 0);
  ASSERT_TRUE(other.sendTo(UdpEndpoint{0x7F000001u, device.getLocalPort()}, out.data(), 24));
  ASSERT_TRUE(device.waitReadable(1.0));
  EXPECT_EQ(device.receive(buf.data(), buf.size()), 24);
  EXPECT_EQ(device.getPeer().port, other.getLocalPort());
}

// Review of issue 14: bind() only read SO_RCVBUF, so a host tuned for DDS (net.core.
// rmem_default of tens of MB) gave a drain bound of tens of thousands of datagrams, tens of ms
// for one flooded poll. bind() asks for kReceiveBufferRequest_bytes; Linux grants twice the
// request, capped at twice net.core.rmem_max.
TEST(UdpSocket, BindAsksForAStatedReceiveBufferWhateverTheHostDefault) {
  std::ifstream rmem_max_file("/proc/sys/net/core/rmem_max");
  std::size_t rmem_max = 0;
  if (!(rmem_max_file >> rmem_max)) GTEST_SKIP() << "no /proc/sys/net/core/rmem_max";
  UdpSocket s = UdpSocket::bind("127.0.0.1", 0);
  EXPECT_EQ(s.getReceiveBufferSize(), 2 * std::min(kReceiveBufferRequest_bytes, rmem_max));
  EXPECT_LE(s.getDrainBound(), kMaxDrainPerPoll);
}

// Whatever the kernel grants (a failed setsockopt leaves the host's default), one drain takes
// at most kMaxDrainPerPoll datagrams, and at least one batch.
TEST(UdpSocket, TheDrainBoundIsClampedWhateverTheKernelGrants) {
  EXPECT_EQ(drainBoundFor(64u << 20), kMaxDrainPerPoll) << "a 64 MiB DDS-tuned buffer";
  EXPECT_EQ(drainBoundFor(2 * kReceiveBufferRequest_bytes), kMaxDrainPerPoll);
  EXPECT_EQ(drainBoundFor(100 * kMinDatagramCharge_bytes), 100u);
  EXPECT_EQ(drainBoundFor(0), static_cast<std::size_t>(kMaxDatagramBatch));
}

TEST(UdpSocket, WaitReadableTimesOut) {
  UdpSocket s = UdpSocket::bind("127.0.0.1", 0);
  EXPECT_FALSE(s.waitReadable(0.02));
  EXPECT_FALSE(s.waitReadable(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(s.waitReadable(-1.0));
}

TEST(UdpSocket, MoveTransfersOwnership) {
  UdpSocket a = UdpSocket::bind("127.0.0.1", 0);
  const std::uint16_t port = a.getLocalPort();
  UdpSocket b(std::move(a));
  EXPECT_FALSE(a.isOpen());  // NOLINT(bugprone-use-after-move)
  EXPECT_TRUE(b.isOpen());
  EXPECT_EQ(b.getLocalPort(), port);
  UdpSocket c;
  c = std::move(b);
  EXPECT_EQ(c.getLocalPort(), port);
  std::array<std::uint8_t, 16> buf{};
  EXPECT_EQ(a.receive(buf.data(), buf.size()), -1);  // NOLINT(bugprone-use-after-move)
  c.close();
  EXPECT_FALSE(c.isOpen());
  // The port is free again.
  UdpSocket d = UdpSocket::bind("127.0.0.1", port);
  EXPECT_EQ(d.getLocalPort(), port);
}

std::string bindError(const std::string& host, std::uint16_t port) {
  try {
    UdpSocket::bind(host, port);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(UdpSocket, BadAddressesThrowNamingThem) {
  // Not an address of this host.
  const std::string not_local = bindError("192.0.2.1", 4321);
  EXPECT_EQ(not_local.rfind("cannot bind UDP 192.0.2.1:4321: ", 0), 0u) << not_local;
  EXPECT_GT(not_local.size(), std::string("cannot bind UDP 192.0.2.1:4321: ").size());
  // Not an address at all.
  const std::string garbage = bindError("300.1.2.3.invalid", 0);
  EXPECT_EQ(garbage.rfind("cannot bind UDP 300.1.2.3.invalid:0: ", 0), 0u) << garbage;
  // The port is taken.
  UdpSocket taken = UdpSocket::bind("127.0.0.1", 0);
  const std::string in_use = bindError("127.0.0.1", taken.getLocalPort());
  EXPECT_NE(in_use.find("127.0.0.1:" + std::to_string(taken.getLocalPort())), std::string::npos);

  UdpSocket s = UdpSocket::bind("127.0.0.1", 0);
  try {
    s.setPeer("no.such.host.invalid", 5000);
    FAIL() << "setPeer accepted a bad host";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no.such.host.invalid:5000"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(s.setPeer("127.0.0.1", 0), std::runtime_error);
  EXPECT_THROW(s.setPeer("", 5000), std::runtime_error);
  EXPECT_FALSE(s.hasPeer());
}

}  // namespace
}  // namespace haptictwin
