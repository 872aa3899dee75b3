// The node <-> device UDP protocol: byte layout, round trips, every rejection, the sequence
// filter and the UDP socket over loopback.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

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
  EXPECT_EQ(kSensorPacketSize, 144u);
  EXPECT_EQ(kSetpointPacketSize, 360u);
  EXPECT_EQ(kMaxPacketJoints, 16);
  EXPECT_EQ(kProtocolVersion, 1);
  EXPECT_EQ(kMagic, 0x4E575448u);
}

TEST(Protocol, SensorPacketRoundTrip) {
  const SensorPacket in = someSensorPacket();
  std::array<std::uint8_t, 200> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  SensorPacket out;
  ASSERT_EQ(decode(buf.data(), kSensorPacketSize, out), DecodeStatus::kOk);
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
  EXPECT_EQ(std::memcmp(buf.data(), again.data(), 96), 0);
  EXPECT_EQ(std::memcmp(buf.data() + 128, again.data() + 128, 16), 0);
  for (std::size_t off = 96; off < 128; off += 8) {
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
  writeLe(buf.data() + 84, 2, 4);  // num_joints = 2; entries 2..6 keep their values
  ASSERT_NE(readF64(buf.data() + 88 + 8 * 5), 0.0);
  ASSERT_NE(readF64(buf.data() + 216 + 8 * 3), 0.0);
  ASSERT_NE(buf[344 + 3], 0);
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
}

TEST(Protocol, SensorByteLayout) {
  SensorPacket in = someSensorPacket();
  in.X_HF = Eigen::Isometry3d::Identity();
  in.X_HF.translation() << 0.25, -4.0, 8.5;
  std::array<std::uint8_t, kSensorPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  EXPECT_EQ(std::memcmp(buf.data(), "HTWN", 4), 0);
  EXPECT_EQ(buf[4], 1);  // version 1, little-endian u16
  EXPECT_EQ(buf[5], 0);
  EXPECT_EQ(buf[6], 1);  // type 1
  EXPECT_EQ(buf[7], 0);
  const std::array<std::uint8_t, 8> seq = {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  EXPECT_EQ(std::memcmp(buf.data() + 8, seq.data(), 8), 0);
  EXPECT_EQ(static_cast<std::int64_t>(readLe(buf.data() + 16, 8)), in.t_device_ns);
  // force x = 1.5 = 0x3FF8000000000000 at offset 24.
  const std::array<std::uint8_t, 8> f64_1_5 = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  EXPECT_EQ(std::memcmp(buf.data() + 24, f64_1_5.data(), 8), 0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(readF64(buf.data() + 24 + 8 * i), in.wrench_F_H[i]);
  EXPECT_EQ(readF64(buf.data() + 72), 0.25);
  EXPECT_EQ(readF64(buf.data() + 80), -4.0);
  EXPECT_EQ(readF64(buf.data() + 88), 8.5);
  EXPECT_EQ(readF64(buf.data() + 96), 1.0);  // w
  EXPECT_EQ(readF64(buf.data() + 104), 0.0);
  EXPECT_EQ(readF64(buf.data() + 112), 0.0);
  EXPECT_EQ(readF64(buf.data() + 120), 0.0);
  EXPECT_EQ(readLe(buf.data() + 128, 4), 5u);  // kDeviceReady | kSensorFault
  EXPECT_EQ(readLe(buf.data() + 132, 4), 0u);  // reserved
  EXPECT_EQ(readLe(buf.data() + 136, 8), 987654321u);
}

TEST(Protocol, SensorQuaternionOrderAndSign) {
  SensorPacket in = someSensorPacket();
  // 90 degrees about x: q = (cos 45, sin 45, 0, 0).
  in.X_HF.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  std::array<std::uint8_t, kSensorPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  EXPECT_NEAR(readF64(buf.data() + 96), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(readF64(buf.data() + 104), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(readF64(buf.data() + 112), 0.0, 1e-15);
  EXPECT_NEAR(readF64(buf.data() + 120), 0.0, 1e-15);
  // 270 degrees about z gives w < 0 from some conversions; the wire form has w >= 0.
  in.X_HF.linear() = Eigen::AngleAxisd(1.5 * M_PI, Eigen::Vector3d::UnitZ()).matrix();
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  EXPECT_GE(readF64(buf.data() + 96), 0.0);
}

TEST(Protocol, SetpointByteLayout) {
  SetpointPacket in = someSetpointPacket();
  in.X_HF_setpoint = Eigen::Isometry3d::Identity();
  in.X_HF_setpoint.translation() << 0.5, 0.0, -1.5;
  in.q[6] = 1.5;
  std::array<std::uint8_t, kSetpointPacketSize> buf{};
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSetpointPacketSize);
  EXPECT_EQ(std::memcmp(buf.data(), "HTWN", 4), 0);
  EXPECT_EQ(readLe(buf.data() + 4, 2), 1u);
  EXPECT_EQ(readLe(buf.data() + 6, 2), 2u);
  EXPECT_EQ(readLe(buf.data() + 8, 8), 77u);
  EXPECT_EQ(static_cast<std::int64_t>(readLe(buf.data() + 16, 8)), in.t_node_ns);
  EXPECT_EQ(readF64(buf.data() + 24), 0.5);
  EXPECT_EQ(readF64(buf.data() + 40), -1.5);
  EXPECT_EQ(readF64(buf.data() + 48), 1.0);   // w
  EXPECT_EQ(readLe(buf.data() + 80, 4), 2u);  // rendering
  EXPECT_EQ(readLe(buf.data() + 84, 4), 7u);
  const std::array<std::uint8_t, 8> f64_1_5 = {0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  EXPECT_EQ(std::memcmp(buf.data() + 88 + 8 * 6, f64_1_5.data(), 8), 0);  // q[6]
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(readF64(buf.data() + 88 + 8 * i), i < 7 ? in.q[i] : 0.0) << i;
    EXPECT_EQ(readF64(buf.data() + 216 + 8 * i), i < 7 ? in.qd[i] : 0.0) << i;
  }
  EXPECT_EQ(buf[344], 0xFF);  // limit[0] = -1
  EXPECT_EQ(buf[347], 1);     // limit[3] = +1
  EXPECT_EQ(buf[345], 0);
}

TEST(Protocol, PeekType) {
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  encode(someSensorPacket(), buf.data(), buf.size());
  EXPECT_EQ(peekType(buf.data(), kSensorPacketSize), PacketType::kSensor);
  encode(someSetpointPacket(), buf.data(), buf.size());
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kSetpoint);
  EXPECT_EQ(peekType(buf.data(), kHeaderSize - 1), PacketType::kUnknown);
  buf[6] = 3;
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kUnknown);
  buf[6] = 2;
  buf[4] = 2;
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kUnknown);
  buf[4] = 1;
  buf[0] = 'X';
  EXPECT_EQ(peekType(buf.data(), kSetpointPacketSize), PacketType::kUnknown);
  EXPECT_EQ(peekType(nullptr, 100), PacketType::kUnknown);
}

TEST(Protocol, ToStringCoversEveryStatus) {
  for (int s = 0; s <= static_cast<int>(DecodeStatus::kBadLimitValue); ++s) {
    const char* text = toString(static_cast<DecodeStatus>(s));
    ASSERT_NE(text, nullptr);
    EXPECT_GT(std::strlen(text), 0u);
  }
  EXPECT_STREQ(toString(DecodeStatus::kOk), "ok");
  EXPECT_STREQ(toString(DecodeStatus::kWrongSize), "wrong size");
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
  bad[4] = 2;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongVersion);
  bad = good;
  bad[5] = 1;  // version 257
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongVersion);
  bad = good;
  bad[6] = 2;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongType);
  bad[6] = 0;
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kWrongType);

  // Every f64 (wrench 24.., position 72.., quaternion 96..) with NaN, +Inf and -Inf.
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  for (std::size_t off = 24; off < 128; off += 8) {
    for (double v : specials) {
      bad = good;
      writeF64(bad.data() + off, v);
      EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kNotFinite)
          << "offset " << off << " value " << v;
    }
  }

  bad = good;
  writeF64(bad.data() + 96, readF64(good.data() + 96) * (1.0 + 1e-5));
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kBadQuaternion);
  for (std::size_t off = 96; off < 128; off += 8) writeF64(bad.data() + off, 0.0);
  EXPECT_EQ(decodeSensor(bad.data(), kSensorPacketSize), DecodeStatus::kBadQuaternion);
}

TEST(Protocol, SensorDecodeNormalisesSlightlyOffQuaternion) {
  std::array<std::uint8_t, kSensorPacketSize> buf{};
  SensorPacket in = someSensorPacket();
  ASSERT_EQ(encode(in, buf.data(), buf.size()), kSensorPacketSize);
  for (std::size_t off = 96; off < 128; off += 8) {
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
  bad[4] = 2;
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kWrongVersion);
  bad = good;
  bad[6] = 1;
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kWrongType);

  // A sensor packet handed to the setpoint decoder (and vice versa) is the wrong type.
  std::array<std::uint8_t, kSensorPacketSize> sensor{};
  encode(someSensorPacket(), sensor.data(), sensor.size());
  EXPECT_EQ(decodeSetpoint(sensor.data(), sensor.size()), DecodeStatus::kWrongType);
  EXPECT_EQ(decodeSensor(good.data(), kSetpointPacketSize), DecodeStatus::kWrongType);

  // Every f64: position 24.., quaternion 48.., q 88.., qd 216.. up to 344.
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
  std::vector<std::size_t> offsets;
  for (std::size_t off = 24; off < 80; off += 8) offsets.push_back(off);
  for (std::size_t off = 88; off < 344; off += 8) offsets.push_back(off);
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
  writeF64(bad.data() + 56, readF64(good.data() + 56) + 1e-5);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadQuaternion);

  bad = good;
  writeLe(bad.data() + 84, 17, 4);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadJointCount);
  writeLe(bad.data() + 84, 0xFFFFFFFFu, 4);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kBadJointCount);
  writeLe(bad.data() + 84, 16, 4);
  EXPECT_EQ(decodeSetpoint(bad.data(), kSetpointPacketSize), DecodeStatus::kOk);

  for (std::size_t i : {std::size_t{0}, std::size_t{15}}) {
    for (std::uint8_t v : {std::uint8_t{2}, std::uint8_t{0xFE}, std::uint8_t{0x80}}) {
      bad = good;
      bad[344 + i] = v;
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
  EXPECT_EQ(f.getNumRestarts(), 0u);
}

TEST(SequenceFilter, FirstPacketCanHaveAnySequence) {
  SequenceFilter f;
  EXPECT_TRUE(f.accept(5000));  // joined a running sender: nothing counted as lost
  EXPECT_EQ(f.getNumLost(), 0u);
  EXPECT_EQ(f.getNumGaps(), 0u);
  EXPECT_TRUE(f.accept(5001));
}

TEST(SequenceFilter, SenderRestartIsDetectedBeyondTheWindow) {
  SequenceFilter f;  // window 64
  for (std::uint64_t s = 1; s <= 1000; ++s) ASSERT_TRUE(f.accept(s));
  EXPECT_FALSE(f.accept(1000 - 64));  // within the window: reordering, dropped
  EXPECT_TRUE(f.accept(1));           // the sender restarted
  EXPECT_EQ(f.getNumRestarts(), 1u);
  EXPECT_EQ(f.getNumLost(), 0u);
  EXPECT_TRUE(f.accept(2));
  EXPECT_FALSE(f.accept(1));
  EXPECT_EQ(f.getLastSequence(), 2u);

  // A restart whose first packets were lost is detected too: 1 and 2 count as lost.
  for (std::uint64_t s = 3; s <= 500; ++s) ASSERT_TRUE(f.accept(s));
  EXPECT_TRUE(f.accept(3));
  EXPECT_EQ(f.getNumRestarts(), 2u);
  EXPECT_EQ(f.getNumLost(), 2u);
  EXPECT_EQ(f.getNumGaps(), 1u);
  EXPECT_EQ(f.getNumStale(), 2u);
}

TEST(SequenceFilter, EarlyRestartLosesAtMostTheWindow) {
  SequenceFilter f(8);
  for (std::uint64_t s = 1; s <= 5; ++s) ASSERT_TRUE(f.accept(s));
  // The sender restarts after 5 packets: 1..5 look like reordering and are dropped.
  for (std::uint64_t s = 1; s <= 4; ++s) EXPECT_FALSE(f.accept(s));
  EXPECT_FALSE(f.accept(5));
  EXPECT_TRUE(f.accept(6));
  EXPECT_EQ(f.getNumRestarts(), 0u);
}

TEST(SequenceFilter, ResetForgetsTheSender) {
  SequenceFilter f;
  for (std::uint64_t s = 1; s <= 10; ++s) ASSERT_TRUE(f.accept(s));
  EXPECT_FALSE(f.accept(3));
  f.reset();
  EXPECT_EQ(f.getLastSequence(), 0u);
  EXPECT_EQ(f.getNumAccepted(), 0u);
  EXPECT_EQ(f.getNumStale(), 0u);
  EXPECT_TRUE(f.accept(3));
  EXPECT_TRUE(f.accept(4));
  EXPECT_EQ(f.getNumRestarts(), 0u);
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
  ASSERT_TRUE(other.sendTo(UdpEndpoint{0x7F000001u, device.getLocalPort()}, out.data(), 16));
  ASSERT_TRUE(device.waitReadable(1.0));
  EXPECT_EQ(device.receive(buf.data(), buf.size()), 16);
  EXPECT_EQ(device.getPeer().port, other.getLocalPort());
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
