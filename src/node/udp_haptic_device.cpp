#include "haptictwin/node/udp_haptic_device.hpp"

#include <algorithm>

namespace haptictwin {

namespace {

std::unique_ptr<PacketAuthenticator> makeAuthenticator(const PresharedKey* key) {
  return key != nullptr ? std::make_unique<PacketAuthenticator>(*key) : nullptr;
}

}  // namespace

UdpHapticDevice::UdpHapticDevice(const std::string& device_host, std::uint16_t device_port,
                                 const std::string& bind_host, std::uint16_t bind_port,
                                 const PresharedKey* key, const NodeLinkConfig& link)
    : name_("udp:" + device_host + ":" + std::to_string(device_port)),
      socket_(UdpSocket::bind(bind_host, bind_port)),
      auth_(makeAuthenticator(key)),
      link_(UdpSocket::resolve(device_host, device_port), auth_.get(), link),
      drain_bound_(socket_.getDrainBound()) {  // empties a full queue every cycle
  socket_.connect(link_.getDevice());
}

void UdpHapticDevice::poll(std::int64_t now_ns, DeviceReading& reading) noexcept {
  reading.fresh = false;
  const std::size_t taken =
      drainSocket(socket_, batch_, drain_bound_,
                  [&](const std::uint8_t* data, std::size_t len, const UdpEndpoint& from) {
                    // A truncated (oversize) datagram keeps kStride bytes: never a valid size.
                    const LinkResult r =
                        link_.receive(data, std::min(len, batch_.kStride), from, now_ns, sensor_);
                    if (r.event == LinkEvent::kAccepted) take(now_ns, reading);
                    // The device forgot our session (it restarted): tell the node at once.
                    if (r.event == LinkEvent::kSessionEnded) reading.session_id = 0;
                  });
  if (taken == drain_bound_) ++stats_.drain_limited;
  // No sample of the session taken for the reconnect timeout (a bridge that reset its sequence,
  // or went silent): a new handshake, and the node starts over as after a device restart.
  if (link_.update(now_ns)) reading.session_id = 0;
}

void UdpHapticDevice::take(std::int64_t now_ns, DeviceReading& reading) noexcept {
  reading.fresh = true;
  reading.valid = true;
  reading.t_ns = now_ns;
  reading.session_id = sensor_.session;
  reading.wrench_F_H = sensor_.wrench_F_H;
  reading.X_HF = sensor_.X_HF;
  reading.flags = sensor_.status;
  const std::uint64_t echo = sensor_.echo_sequence;
  if (sensor_.session == rtt_session_ && echo != 0 && echo <= last_sent_sequence_ &&
      last_sent_sequence_ - echo < sent_ns_.size()) {
    round_trip_.add(now_ns - sent_ns_[echo & 255u]);
  }
}

void UdpHapticDevice::send(std::int64_t now_ns, const DeviceCommand& command) noexcept {
  if (!link_.isBound()) {
    const std::size_t len = link_.makeHello(now_ns, out_.data(), out_.size());
    if (len > 0 && !socket_.send(out_.data(), len)) ++stats_.hello_send_errors;
    return;
  }
  setpoint_.t_node_ns = now_ns;
  setpoint_.X_HF_setpoint = command.X_HF_setpoint;
  setpoint_.node_state = static_cast<std::uint32_t>(command.state);
  setpoint_.num_joints = command.num_joints;
  setpoint_.q = command.q;
  setpoint_.qd = command.qd;
  setpoint_.limit = command.limit;
  const std::size_t len = link_.encodeSetpoint(setpoint_, out_.data(), out_.size());
  rtt_session_ = setpoint_.session;
  last_sent_sequence_ = setpoint_.sequence;
  sent_ns_[setpoint_.sequence & 255u] = now_ns;
  if (len > 0 && socket_.send(out_.data(), len)) {
    ++stats_.sent;
  } else {
    ++stats_.send_errors;
  }
}

std::string UdpHapticDevice::describeConnectFailure() const {
  if (link_.getVersion1SinceSessionStart() > 0) return kVersion1Message;
  const RefuseReason why = link_.getLastRefusal();
  const char* fix = "";
  switch (why) {
    case RefuseReason::kNone:
    case RefuseReason::kUnknownSession:
      return "";
    case RefuseReason::kBusy:
      fix = "another node is bound to it; stop that node or wait for its session to time out";
      break;
    case RefuseReason::kVersion:
      fix = "it speaks another protocol version (docs/protocol.md#versioning)";
      break;
    case RefuseReason::kTagRequired:
      fix = "give the node the device's --key-file";
      break;
    case RefuseReason::kTagUnexpected:
      fix = "give the device the node's --key-file, or leave the node's out";
      break;
  }
  return std::string("the device refused: ") + toString(why) + "; " + fix;
}

DeviceLinkStats UdpHapticDevice::getLinkStats() const {
  // One source of truth: the session's counters, in the node's summary vocabulary.
  const LinkSessionStats& l = link_.getStats();
  DeviceLinkStats s = stats_;
  s.received = l.accepted;
  s.rejected = l.rejects.get(LinkReject::kMalformed);
  s.duplicates = l.rejects.get(LinkReject::kDuplicate);
  s.stale = l.rejects.get(LinkReject::kStale);
  s.lost = l.lost;
  s.foreign = l.rejects.get(LinkReject::kForeignSource);
  s.rejects = l.rejects;
  s.sessions_started = l.sessions_started;
  s.sessions_ended = l.sessions_ended;
  s.hellos = l.hellos;
  s.reconnects = l.reconnects;
  s.refusals = l.refusals;
  s.kernel_drops = socket_.getNumKernelDrops();
  s.receive_buffer_bytes = socket_.getReceiveBufferSize();
  s.drain_bound = drain_bound_;
  return s;
}

}  // namespace haptictwin
