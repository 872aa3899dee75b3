// Writes valid datagrams of both packet kinds into a directory, one file each: the seed corpus of
// fuzz_protocol, made with the library's own encode() so that it follows the protocol version.
// Usage: haptictwin-fuzz-protocol-seeds DIR
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "haptictwin/node/protocol.hpp"

namespace {

void writeSeed(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) {
    std::fprintf(stderr, "haptictwin-fuzz-protocol-seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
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
    haptictwin::SensorPacket s;
    s.sequence = 258 + static_cast<std::uint64_t>(n);
    s.t_device_ns = 1'000'000'000;
    s.wrench_F_H << 1.5, 0.0, -9.81, 0.01, -0.2, 3.0;
    s.X_HF = X;
    s.status = haptictwin::SensorPacket::kDeviceReady;
    s.echo_sequence = 257;
    std::array<std::uint8_t, haptictwin::kSensorPacketSize> sb{};
    haptictwin::encode(s, sb.data(), sb.size());
    writeSeed(dir + "/sensor-" + std::to_string(n), sb.data(), sb.size());

    haptictwin::SetpointPacket p;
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
    std::array<std::uint8_t, haptictwin::kSetpointPacketSize> pb{};
    haptictwin::encode(p, pb.data(), pb.size());
    writeSeed(dir + "/setpoint-" + std::to_string(n), pb.data(), pb.size());
    ++n;
  }
  return 0;
}
