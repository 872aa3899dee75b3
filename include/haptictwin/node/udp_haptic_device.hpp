// The node's end of the UDP bridge (docs/protocol.md): receives SensorPackets from a device-side
// process beside the haptic robot's driver and sends it one SetpointPacket per cycle. Malformed,
// duplicate, reordered and foreign datagrams are rejected and counted, never acted on.
#pragma once

#include <array>
#include <string>

#include "haptictwin/node/cycle_stats.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/udp_socket.hpp"

namespace haptictwin {

class UdpHapticDevice final : public HapticDevice {
 public:
  /// Binds bind_host:bind_port (port 0: ephemeral) and talks to device_host:device_port.
  /// Throws std::runtime_error naming the address that cannot be bound or resolved.
  UdpHapticDevice(const std::string& device_host, std::uint16_t device_port,
                  const std::string& bind_host = "127.0.0.1", std::uint16_t bind_port = 0);

  const char* getName() const override { return name_.c_str(); }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override;
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override;
  DeviceLinkStats getLinkStats() const override;

  std::uint16_t getLocalPort() const { return socket_.getLocalPort(); }
  const UdpEndpoint& getLocalEndpoint() const { return socket_.getLocalEndpoint(); }
  /// Round trip from sending a setpoint to receiving a sample that echoes it (ns).
  const DurationHistogram& getRoundTrip() const { return round_trip_; }

 private:
  std::string name_;
  UdpSocket socket_;
  UdpEndpoint device_;
  SequenceFilter filter_;
  DeviceLinkStats stats_;
  std::uint64_t next_sequence_ = 1;
  std::array<std::int64_t, 256> sent_ns_{};  // send time by sequence & 255, for round trips
  DurationHistogram round_trip_{1000, 1'000'000'000};
  std::array<std::uint8_t, kMaxPacketSize + 1> buf_{};
  SensorPacket sensor_;
  SetpointPacket setpoint_;
};

}  // namespace haptictwin
