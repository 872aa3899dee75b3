#include "haptictwin/node/udp_haptic_device.hpp"

namespace haptictwin {

UdpHapticDevice::UdpHapticDevice(const std::string& device_host, std::uint16_t device_port,
                                 const std::string& bind_host, std::uint16_t bind_port)
    : name_("udp:" + device_host + ":" + std::to_string(device_port)),
      socket_(UdpSocket::bind(bind_host, bind_port)),
      device_(UdpSocket::resolve(device_host, device_port)) {
  socket_.setPeer(device_);
}

void UdpHapticDevice::poll(std::int64_t now_ns, DeviceReading& reading) noexcept {
  reading.fresh = false;
  UdpEndpoint from;
  // At most 64 datagrams per cycle: a flood cannot stretch the cycle; the rest waits.
  for (int k = 0; k < 64; ++k) {
    const long len = socket_.receive(buf_.data(), buf_.size(), &from);
    if (len < 0) break;
    if (from != device_) {
      ++stats_.foreign;
      continue;
    }
    const DecodeStatus status = decode(buf_.data(), static_cast<std::size_t>(len), sensor_);
    if (status != DecodeStatus::kOk) {
      ++stats_.rejected;
      ++stats_.rejected_by_reason[static_cast<std::size_t>(status) & 15u];
      continue;
    }
    if (!filter_.accept(sensor_.sequence)) continue;  // duplicate or overtaken: counted there
    ++stats_.received;
    reading.fresh = true;
    reading.valid = true;
    reading.t_ns = now_ns;
    reading.wrench_F_H = sensor_.wrench_F_H;
    reading.X_HF = sensor_.X_HF;
    reading.flags = sensor_.status;
    const std::uint64_t echo = sensor_.echo_sequence;
    if (echo != 0 && echo < next_sequence_ && next_sequence_ - echo <= sent_ns_.size()) {
      round_trip_.add(now_ns - sent_ns_[echo & 255u]);
    }
  }
}

void UdpHapticDevice::send(std::int64_t now_ns, const DeviceCommand& command) noexcept {
  setpoint_.sequence = next_sequence_++;
  setpoint_.t_node_ns = now_ns;
  setpoint_.X_HF_setpoint = command.X_HF_setpoint;
  setpoint_.node_state = static_cast<std::uint32_t>(command.state);
  setpoint_.num_joints = command.num_joints;
  setpoint_.q = command.q;
  setpoint_.qd = command.qd;
  setpoint_.limit = command.limit;
  sent_ns_[setpoint_.sequence & 255u] = now_ns;
  const std::size_t len = encode(setpoint_, buf_.data(), buf_.size());
  if (len > 0 && socket_.send(buf_.data(), len)) {
    ++stats_.sent;
  } else {
    ++stats_.send_errors;
  }
}

DeviceLinkStats UdpHapticDevice::getLinkStats() const {
  DeviceLinkStats s = stats_;
  s.duplicates = filter_.getNumDuplicates();
  s.stale = filter_.getNumStale();
  s.lost = filter_.getNumLost();
  return s;
}

}  // namespace haptictwin
