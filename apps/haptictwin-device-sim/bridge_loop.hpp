// The bridge loop of haptictwin-device-sim: the template for a bridge between one haptictwin-node
// and a real haptic robot (docs/protocol.md, "Writing a bridge"). Once per robot period:
//   1. every pending datagram goes through one DeviceLinkSession, which binds one node (Hello,
//      Welcome, first Setpoint), answers the handshake and refuses the rest; only the bound
//      session's setpoints reach the robot;
//   2. the bridge's own setpoint watchdog: no setpoint for setpoint_timeout_s -> hold still;
//   3. the robot's period: BridgeRobot::step(), in a bridge the driver's call;
//   4. one SensorPacket with the robot's newest sample, only to the bound node.
// To write a bridge, implement BridgeRobot with the robot's driver and call runBridge().
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/udp_socket.hpp"
#include "haptictwin/types.hpp"
#include "haptictwin/wrench_sign.hpp"

namespace haptictwin {

/// The robot behind the bridge: here the simulated station (simulated_robot.hpp), in a bridge the
/// driver's connection. Called from the bridge's period: nothing here may block for long.
class BridgeRobot {
 public:
  virtual ~BridgeRobot() = default;
  /// The node's command: its state and the flange setpoint X_HF in H (m), as last accepted, or
  /// kConnecting (hold still) from the watchdog.
  virtual void applyCommand(const DeviceCommand& command) = 0;
  /// One robot period (1 / rate_hz s): move towards the setpoint, read the sensor.
  virtual void step() = 0;
  /// The newest wrench that the operator applied at F in H (N, N m; the applied convention,
  /// haptictwin/wrench_sign.hpp).
  virtual Vector6d getMeasuredWrench_F_H() const = 0;
  /// The flange's newest pose in H (m).
  virtual Eigen::Isometry3d getX_HF() const = 0;
};

struct BridgeConfig {
  double rate_hz = 1000.0;           ///< robot periods and samples per second (Hz)
  double duration_s = 0.0;           ///< stop after this long (s); 0: only on `stop`
  double setpoint_timeout_s = 0.05;  ///< the watchdog's bound (s)
  bool exit_on_stop = false;         ///< stop when the node says it stops
  SensorReports sensor_reports = SensorReports::kApplied;  ///< what the samples carry
};

/// The link as the bridge sees it: the session, the last accepted setpoint and when, and the
/// command given to the robot.
struct BridgeLink {
  std::unique_ptr<DeviceLinkSession> session;
  SetpointPacket setpoint;
  std::int64_t last_setpoint_ns = -1;
  bool stopping = false;  ///< the node said it stops
  DeviceCommand command;
};

/// The test processes' seam (fault_injection.hpp): what happens between the robot's period and
/// the sample. A bridge passes none; the defaults are the fault-free bridge.
class BridgeFaults {
 public:
  virtual ~BridgeFaults() = default;
  /// After the robot's period; true when `link` was replaced (a restart): no sample this period.
  virtual bool restartAfterPeriod(BridgeLink& /*link*/) { return false; }
  /// While bound, before the sample: true to withhold it (an outage).
  virtual bool withholdSample() { return false; }
  /// Sends the encoded sample buf[0, len) to `to`; false when it was not sent in this period.
  virtual bool send(UdpSocket& socket, const UdpEndpoint& to, std::uint8_t* buf, std::size_t len) {
    socket.sendTo(to, buf, len);
    return true;
  }
};

struct BridgeRun {
  std::uint64_t samples_sent = 0;
  std::uint64_t skipped_cycles = 0;  ///< periods the clock skipped (late wake-ups)
};

/// Serves `robot` to the node on `socket` through `link` (its session made by the caller) until
/// `stop`, the node's stop (exit_on_stop) or duration_s. Nothing in a period allocates.
BridgeRun runBridge(UdpSocket& socket, BridgeLink& link, BridgeRobot& robot,
                    const BridgeConfig& config, const std::atomic<bool>& stop,
                    BridgeFaults* faults = nullptr);

}  // namespace haptictwin
