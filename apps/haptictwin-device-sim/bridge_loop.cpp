#include "bridge_loop.hpp"

#include <algorithm>
#include <array>

#include "haptictwin/node/periodic_clock.hpp"

namespace haptictwin {
namespace {

// Part 1: every pending datagram through the session, at most a full queue per period (a flood
// cannot stretch the period; the bound node's newest setpoint is the one used). Replies
// (Welcome, Refuse) go to the datagram's sender; accepted setpoints to the robot.
template <class Batch>
void receiveDatagrams(UdpSocket& socket, Batch& batch, BridgeLink& link, BridgeRobot& robot,
                      std::int64_t now) {
  std::array<std::uint8_t, kMaxPacketSize> reply{};
  drainSocket(socket, batch, socket.getDrainBound(),
              [&](const std::uint8_t* data, std::size_t len, const UdpEndpoint& from) {
                const LinkResult r =
                    link.session->receive(data, std::min(len, Batch::kStride), from, now,
                                          link.setpoint, reply.data(), reply.size());
                if (r.reply_size > 0) socket.sendTo(from, reply.data(), r.reply_size);
                if (r.event != LinkEvent::kAccepted) return;
                link.last_setpoint_ns = now;
                link.stopping =
                    link.setpoint.node_state == static_cast<std::uint32_t>(NodeState::kStopping);
                link.command.state = static_cast<NodeState>(link.setpoint.node_state);
                link.command.X_HF_setpoint = link.setpoint.X_HF_setpoint;
                robot.applyCommand(link.command);
              });
}

// Part 2: the bridge's own watchdog. No setpoint for setpoint_timeout_s: hold still where the
// robot is, and say so (not ready) until setpoints come back. True while holding.
bool holdIfSilent(BridgeLink& link, double setpoint_timeout_s, std::int64_t now,
                  BridgeRobot& robot) {
  const bool holding =
      link.last_setpoint_ns >= 0 && (now - link.last_setpoint_ns) * 1e-9 > setpoint_timeout_s;
  if (holding) {
    link.command.state = NodeState::kConnecting;
    robot.applyCommand(link.command);
  }
  return holding;
}

// Part 4: the robot's newest sample, to the bound node only (nothing while unbound).
// A real sensor reports either convention (haptictwin/wrench_sign.hpp); this one as told.
bool sendSample(UdpSocket& socket, BridgeLink& link, const BridgeRobot& robot,
                SensorReports reports, bool holding, std::int64_t now, BridgeFaults& faults) {
  SensorPacket sample;
  sample.t_device_ns = now;
  sample.wrench_F_H = asReported(reports, robot.getMeasuredWrench_F_H());
  sample.X_HF = robot.getX_HF();
  sample.status = holding ? 0u : SensorPacket::kDeviceReady;  // honest: not following now
  std::array<std::uint8_t, kMaxPacketSize> out{};
  const std::size_t len = link.session->encodeSensor(sample, out.data(), out.size());
  return len > 0 && faults.send(socket, link.session->getNode(), out.data(), len);
}

}  // namespace

BridgeRun runBridge(UdpSocket& socket, BridgeLink& link, BridgeRobot& robot,
                    const BridgeConfig& config, const std::atomic<bool>& stop,
                    BridgeFaults* faults) {
  BridgeFaults none;
  BridgeFaults& f = faults ? *faults : none;
  auto batch = std::make_unique<DatagramBatch<kMaxPacketSize + 1>>();  // once, not per period
  BridgeRun run;
  PeriodicClock clock(static_cast<std::int64_t>(1e9 / config.rate_hz));
  clock.start();
  const std::int64_t t0 = monotonicNow_ns();
  while (!stop.load() && !(config.exit_on_stop && link.stopping) &&
         !(config.duration_s > 0.0 && (monotonicNow_ns() - t0) * 1e-9 > config.duration_s)) {
    clock.waitNext();
    const std::int64_t now = monotonicNow_ns();
    receiveDatagrams(socket, *batch, link, robot, now);  // part 1
    link.session->update(now);  // a silent node's binding ends after the session timeout
    const bool holding = holdIfSilent(link, config.setpoint_timeout_s, now, robot);  // part 2
    robot.step();  // part 3: the robot's period
    if (f.restartAfterPeriod(link)) continue;
    if (link.session->isBound() && !f.withholdSample() &&
        sendSample(socket, link, robot, config.sensor_reports, holding, now, f)) {  // part 4
      ++run.samples_sent;
    }
  }
  run.skipped_cycles = clock.getNumSkipped();
  return run;
}

}  // namespace haptictwin
