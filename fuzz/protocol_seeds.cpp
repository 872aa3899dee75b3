// Writes valid datagrams of every packet type, untagged and sealed with fuzz_protocol's key, into
// a directory, one file each: the seed corpus of fuzz_protocol, made with the library's own
// encode() and PacketAuthenticator so that it follows the protocol version.
// Usage: haptictwin-fuzz-protocol-seeds DIR
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/protocol.hpp"
#include "protocol_fuzz_key.hpp"

namespace {

using Buffer = std::array<std::uint8_t, haptictwin::kMaxPacketSize>;

void writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "haptictwin-fuzz-protocol-seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

// Encodes packet and writes it as path, then sealed with the key as path-tagged.
template <class Packet>
void writeSeed(const std::string& path, const Packet& packet) {
  static haptictwin::PacketAuthenticator auth(
      haptictwin::PresharedKey::fromHex(haptictwin::fuzz::kProtocolFuzzKeyHex, "fuzz key"));
  Buffer buf{};
  const std::size_t n = haptictwin::encode(packet, buf.data(), buf.size());
  writeFile(path, buf.data(), n);
  const std::size_t sealed = auth.seal(buf.data(), n, buf.size());
  writeFile(path + "-tagged", buf.data(), sealed);
}

Eigen::Isometry3d pose(double angle_rad, const Eigen::Vector3d& axis, const Eigen::Vector3d& p_m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  X.translation() = p_m;
  return X;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  // Identity, a generic rotation, and a half turn (w = 0: the quaternion's sign is free).
  const Eigen::Isometry3d poses[] = {
      pose(0.0, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.5, 0.0, 0.25)),
      pose(0.7, Eigen::Vector3d(1.0, -2.0, 0.5), Eigen::Vector3d(0.1, -0.5, 1.0 / 3.0)),
      pose(M_PI, Eigen::Vector3d(0.0, 1.0, 1.0), Eigen::Vector3d(-0.3, 0.2, 0.9))};
  int n = 0;
  for (const Eigen::Isometry3d& X : poses) {
    const std::uint64_t session = 0x0123456789ABCDEFULL + static_cast<std::uint64_t>(n);
    haptictwin::SensorPacket s;
    s.session = session;
    s.sequence = 258 + static_cast<std::uint64_t>(n);
    s.t_device_ns = 1'000'000'000;
    s.wrench_F_H << 1.5, 0.0, -9.81, 0.01, -0.2, 3.0;
    s.X_HF = X;
    s.status = haptictwin::SensorPacket::kDeviceReady;
    s.echo_sequence = 257;
    writeSeed(dir + "/sensor-" + std::to_string(n), s);

    haptictwin::SetpointPacket p;
    p.session = session;
    p.sequence = 77 + static_cast<std::uint64_t>(n);
    p.t_node_ns = 5'000'000'001;
    p.X_HF_setpoint = X;
    p.node_state = static_cast<std::uint32_t>(n + 1);
    p.num_joints = 7 * n;  // 0, 7 and 14 joints
    for (int i = 0; i < p.num_joints; ++i) {
      p.q[i] = 0.1 * i - 0.3;
      p.qd[i] = -0.01 * i * i;
      p.limit[i] = static_cast<std::int8_t>(i % 3 - 1);
    }
    writeSeed(dir + "/setpoint-" + std::to_string(n), p);
    ++n;
  }
  haptictwin::HelloPacket hello;
  hello.sequence = 1;
  for (std::size_t i = 0; i < hello.node_nonce.size(); ++i) {
    hello.node_nonce[i] = static_cast<std::uint8_t>(0xA0 + i);
  }
  writeSeed(dir + "/hello", hello);
  haptictwin::WelcomePacket welcome;
  welcome.session = 0x0123456789ABCDEFULL;
  welcome.sequence = 1;
  welcome.node_nonce = hello.node_nonce;
  writeSeed(dir + "/welcome", welcome);
  for (std::uint32_t reason = 1; reason <= haptictwin::kMaxRefuseReason; ++reason) {
    haptictwin::RefusePacket refuse;
    refuse.reason = static_cast<haptictwin::RefuseReason>(reason);
    refuse.session =
        refuse.reason == haptictwin::RefuseReason::kUnknownSession ? welcome.session : 0;
    refuse.sequence = 1 + reason;
    if (refuse.reason != haptictwin::RefuseReason::kUnknownSession)
      refuse.echo_nonce = hello.node_nonce;
    writeSeed(dir + "/refuse-" + std::to_string(reason), refuse);
  }
  return 0;
}
