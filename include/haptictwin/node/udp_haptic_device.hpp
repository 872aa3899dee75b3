// The node's end of the UDP bridge (docs/protocol.md): binds one session with a device-side
// process beside the haptic robot's driver (NodeLinkSession: Hello, Welcome), then receives its
// SensorPackets and sends it one SetpointPacket per cycle. Everything else (foreign, malformed,
// other sessions, replays, bad tags) is rejected and counted by reason, never acted on.
//
// Drain policy (docs/protocol.md, "Drain policy"): the socket is connect()ed to the device, so
// the kernel drops datagrams from any other address before they take queue space; each cycle
// then takes every pending datagram, in recvmmsg batches, up to the queue's capacity, so the
// newest sample of the bound session in the queue is always the one used.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "haptictwin/node/cycle_stats.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/udp_socket.hpp"

namespace haptictwin {

class UdpHapticDevice final : public HapticDevice {
 public:
  /// Binds bind_host:bind_port (port 0: ephemeral), connect()s to device_host:device_port and
  /// talks only to it. key (may be null: no authentication) is copied; both ends need the same.
  /// Throws std::runtime_error naming the address that cannot be bound, resolved or connected,
  /// std::invalid_argument for a bad link setting.
  UdpHapticDevice(const std::string& device_host, std::uint16_t device_port,
                  const std::string& bind_host = "127.0.0.1", std::uint16_t bind_port = 0,
                  const PresharedKey* key = nullptr, const NodeLinkConfig& link = {});

  const char* getName() const override { return name_.c_str(); }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override;
  /// Bound: this cycle's setpoint; connecting: a Hello when its interval has passed.
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override;
  DeviceLinkStats getLinkStats() const override;

  std::uint16_t getLocalPort() const { return socket_.getLocalPort(); }
  const UdpEndpoint& getLocalEndpoint() const { return socket_.getLocalEndpoint(); }
  /// The current session (0 while connecting).
  std::uint64_t getSessionId() const { return link_.getSessionId(); }
  const NodeLinkSession& getLinkSession() const { return link_; }
  /// The most datagrams one poll() takes: the receive queue's capacity (UdpSocket).
  std::size_t getDrainBound() const { return drain_bound_; }
  /// Why no session came about, for the connect-timeout message (not real-time): the device's
  /// last refusal since the last session started and what to do about it, a version 1 peer
  /// since then, or "" if neither (the device never answered, or its samples were not usable).
  std::string describeConnectFailure() const;
  /// Round trip from sending a setpoint to receiving a sample that echoes it (ns).
  const DurationHistogram& getRoundTrip() const { return round_trip_; }

 private:
  void take(std::int64_t now_ns, DeviceReading& reading) noexcept;

  std::string name_;
  UdpSocket socket_;
  std::unique_ptr<PacketAuthenticator> auth_;  // null: no key
  NodeLinkSession link_;
  std::size_t drain_bound_;
  DeviceLinkStats stats_;
  // Round trips of this session's setpoints: send time by sequence & 255.
  std::uint64_t rtt_session_ = 0, last_sent_sequence_ = 0;
  std::array<std::int64_t, 256> sent_ns_{};
  DurationHistogram round_trip_{1000, 1'000'000'000};
  DatagramBatch<kMaxPacketSize + 1> batch_;  // +1: an oversize datagram shows as wrong size
  std::array<std::uint8_t, kMaxPacketSize> out_{};
  SensorPacket sensor_;
  SetpointPacket setpoint_;
};

}  // namespace haptictwin
