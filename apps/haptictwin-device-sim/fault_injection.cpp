#include "fault_injection.hpp"

#include <algorithm>
#include <memory>

#include "haptictwin/node/periodic_clock.hpp"

namespace haptictwin {
namespace {

// Corrupts a valid packet in one of four ways, in turn (a tagged one then fails its tag first).
std::size_t corrupt(std::uint8_t* buf, std::size_t len, std::uint64_t k) {
  switch (k % 4) {
    case 0:
      return len - 3;  // wrong size
    case 1:
      buf[4] = kProtocolVersion + 1;
      return len;  // another version
    case 2: {      // NaN in fx, the first f64 after the header and t_device_ns
      const std::uint64_t nan_bits = 0x7FF8000000000000ull;
      for (std::size_t i = 0; i < 8; ++i) {
        buf[kHeaderSize + 8 + i] = static_cast<std::uint8_t>(nan_bits >> (8 * i));
      }
      return len;
    }
    default:
      buf[0] ^= 0xFF;
      return len;  // bad magic
  }
}

}  // namespace

double FaultInjector::calcTimeSinceGrip_s() {
  if (!robot_.getStation().isGripped()) {
    grip_ns_ = -1;  // a restart forgets the grip: the next one starts the clock again
    return -1.0;
  }
  const std::int64_t now_ns = monotonicNow_ns();
  if (grip_ns_ < 0) grip_ns_ = now_ns;
  return static_cast<double>(now_ns - grip_ns_) * 1e-9;
}

bool FaultInjector::restartAfterPeriod(BridgeLink& link) {
  const SimulatedStation& station = robot_.getStation();
  if (restarted_ || f_.restart_at_s < 0.0 || calcTimeSinceGrip_s() < f_.restart_at_s) {
    return false;
  }
  restarted_ = true;
  held_len_ = 0;  // a restarted process holds nothing back
  const Eigen::Isometry3d& offset = f_.restart_offset_X;
  Eigen::Isometry3d X_HF = station.getX_HF();
  X_HF.translation() += offset.translation();
  X_HF.linear() = offset.linear() * X_HF.linear();
  n_.link_before_restarts += link.session->getStats();  // what the restart forgets
  link = BridgeLink{};
  link.session = std::make_unique<DeviceLinkSession>(auth_, link_config_);
  robot_.restartAt(X_HF);
  grip_ns_ = -1;  // the restarted station grips anew: an outage counts from that grip
  ++n_.restarts;
  return true;
}

bool FaultInjector::withholdSample() {
  const double t = calcTimeSinceGrip_s();
  const bool out = t >= 0.0 && f_.outage_at_s >= 0.0 && t >= f_.outage_at_s &&
                   t < f_.outage_at_s + f_.outage_for_s;
  if (out) ++n_.outage_skipped;
  return out;
}

bool FaultInjector::send(UdpSocket& socket, const UdpEndpoint& to, std::uint8_t* buf,
                         std::size_t len) {
  if (uniform_(rng_) < f_.loss) {
    ++n_.lost;
    return false;
  }
  if (uniform_(rng_) < f_.malformed) len = corrupt(buf, len, n_.malformed++);
  if (held_len_ == 0 && uniform_(rng_) < f_.reorder) {
    std::copy(buf, buf + len, held_.begin());  // sent after the next one
    held_len_ = len;
    ++n_.reordered;
    return false;
  }
  const std::int64_t before_send = monotonicNow_ns();
  socket.sendTo(to, buf, len);
  const std::int64_t after_send = monotonicNow_ns();
  if (n_.outage_skipped > 0 && outage_gap_max_s_ < 0.0) {
    // The first sample after the outage: how far apart it and the last one before it were sent.
    outage_gap_min_s_ = static_cast<double>(before_send - last_after_send_ns_) * 1e-9;
    outage_gap_max_s_ = static_cast<double>(after_send - last_before_send_ns_) * 1e-9;
  }
  last_before_send_ns_ = before_send;
  last_after_send_ns_ = after_send;
  if (uniform_(rng_) < f_.duplicate) {
    socket.sendTo(to, buf, len);
    ++n_.duplicated;
  }
  if (held_len_ > 0) {
    socket.sendTo(to, held_.data(), held_len_);
    held_len_ = 0;
  }
  return true;
}

}  // namespace haptictwin
