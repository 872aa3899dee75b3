// libFuzzer target: the UDP protocol decoder on arbitrary datagrams, as both packet kinds. Any
// DecodeStatus is a pass; a crash, UB, or an accepted packet that does not survive
// decode(encode(decoded)) is a finding: every field comes back bit for bit, except the rotation,
// which goes through a quaternion and back (kRotationTolerance).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "fuzz_support.hpp"
#include "haptictwin/node/protocol.hpp"

namespace {

using haptictwin::DecodeStatus;
using haptictwin::fuzz::finding;

// Largest element-wise difference allowed between a decoded rotation and the one decoded again
// after encode(): matrix -> quaternion -> matrix costs a few ulps per element in each conversion
// and in the normalisation, amplified at most 4x by the quaternion-to-matrix map (its partial
// derivatives are bounded by 2 |q| = 2 per term, two terms); 64 eps bounds that with margin.
constexpr double kRotationTolerance = 64 * std::numeric_limits<double>::epsilon();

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

void checkSensor(const std::uint8_t* data, std::size_t size) {
  haptictwin::SensorPacket p;
  if (haptictwin::decode(data, size, p) != DecodeStatus::kOk) return;
  std::array<std::uint8_t, haptictwin::kSensorPacketSize> buf{};
  if (haptictwin::encode(p, buf.data(), buf.size()) != buf.size()) finding("sensor: encode failed");
  haptictwin::SensorPacket q;
  const DecodeStatus again = haptictwin::decode(buf.data(), buf.size(), q);
  if (again != DecodeStatus::kOk) {
    finding(std::string("sensor: re-encoded packet rejected: ") + haptictwin::toString(again));
  }
  bool same = p.sequence == q.sequence && p.t_device_ns == q.t_device_ns && p.status == q.status &&
              p.echo_sequence == q.echo_sequence;
  for (int i = 0; i < 6; ++i) same = same && sameBits(p.wrench_F_H[i], q.wrench_F_H[i]);
  if (!same) finding("sensor: a field changed in decode(encode())");
  checkPose(p.X_HF, q.X_HF, "sensor");
}

void checkSetpoint(const std::uint8_t* data, std::size_t size) {
  haptictwin::SetpointPacket p;
  if (haptictwin::decode(data, size, p) != DecodeStatus::kOk) return;
  if (p.num_joints < 0 || p.num_joints > haptictwin::kMaxPacketJoints) {
    finding("setpoint: decoded num_joints out of range");
  }
  std::array<std::uint8_t, haptictwin::kSetpointPacketSize> buf{};
  if (haptictwin::encode(p, buf.data(), buf.size()) != buf.size()) {
    finding("setpoint: encode failed");
  }
  haptictwin::SetpointPacket q;
  const DecodeStatus again = haptictwin::decode(buf.data(), buf.size(), q);
  if (again != DecodeStatus::kOk) {
    finding(std::string("setpoint: re-encoded packet rejected: ") + haptictwin::toString(again));
  }
  bool same = p.sequence == q.sequence && p.t_node_ns == q.t_node_ns &&
              p.node_state == q.node_state && p.num_joints == q.num_joints;
  if (!same) finding("setpoint: a header field changed in decode(encode())");
  for (std::size_t k = 0; k < p.q.size(); ++k) {
    if (!sameBits(p.q[k], q.q[k]) || !sameBits(p.qd[k], q.qd[k]) || p.limit[k] != q.limit[k]) {
      finding("setpoint: joint entry " + std::to_string(k) + " changed in decode(encode()) (" +
              std::to_string(p.num_joints) + " joints)");
    }
  }
  checkPose(p.X_HF_setpoint, q.X_HF_setpoint, "setpoint");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  checkSensor(data, size);
  checkSetpoint(data, size);
  (void)haptictwin::peekType(data, size);
  return 0;
}
