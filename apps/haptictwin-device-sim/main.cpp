// haptictwin-device-sim: the reference device-side process of the UDP bridge (docs/protocol.md),
// and the template for a bridge to a real robot. It serves a simulated haptic robot (and a
// simulated operator who grips the handle once the node renders) to one haptictwin-node.
//
// The template is bridge_loop.{hpp,cpp}: the loop once per robot period, with the robot behind
// BridgeRobot (here simulated_robot.hpp; in a bridge, the driver). This file is the wiring: the
// options, the socket and key, the real-time request, the stop signals and the summary. The
// fault injection (fault_injection.hpp, for the tests) is not part of the template.
#include <iostream>
#include <memory>
#include <stdexcept>

#include <boost/program_options.hpp>

#include "app_options.hpp"
#include "bridge_loop.hpp"
#include "device_sim_options.hpp"
#include "fault_injection.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/node/link_report.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "simulated_robot.hpp"
#include "stop_signals.hpp"

namespace po = boost::program_options;
using namespace haptictwin;

namespace {

void printSummary(const BridgeRun& run, const FaultCounts& n, const LinkSessionStats& link,
                  const FaultInjector& faults, std::uint64_t kernel_drops) {
  std::cout << "haptictwin-device-sim: " << run.samples_sent << " samples sent (" << n.lost
            << " dropped, " << n.duplicated << " duplicated, " << n.reordered << " reordered, "
            << n.malformed << " malformed, " << n.outage_skipped << " withheld in the outage); "
            << link.accepted << " setpoints used; " << link.rejects.total() << " rejected (";
  printRejects(std::cout, link.rejects);
  std::cout << "); " << link.sessions_started << " sessions bound, " << link.sessions_ended
            << " ended, " << n.restarts << " restarts; " << link.hellos << " hellos answered, "
            << link.hellos_unanswered << " unanswered, "
            << link.refusals[static_cast<std::size_t>(RefuseReason::kBusy)] << " busy, "
            << link.refusals[static_cast<std::size_t>(RefuseReason::kUnknownSession)]
            << " unknown-session refusals (" << link.refusals_rate_limited << " rate-limited); "
            << kernel_drops << " kernel drops (full queue); " << run.skipped_cycles
            << " cycles skipped by the clock" << std::endl;
  if (faults.getOutageGapMax_s() >= 0.0) {
    std::cout.precision(9);  // ns
    std::cout << "haptictwin-device-sim: the samples around the outage were sent "
              << faults.getOutageGapMin_s() << " to " << faults.getOutageGapMax_s() << " s apart"
              << std::endl;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    app::DeviceSimOptions o;
    if (!app::parseDeviceSimOptions(argc, argv, o, std::cout)) return 0;
    const HostPort at = parseHostPort("listen", o.listen);
    UdpSocket socket = UdpSocket::bind(at.host, at.port);
    // The key is read once, before anything is served; without one, tagged datagrams are refused.
    std::unique_ptr<PacketAuthenticator> auth;
    if (!o.key_file.empty()) {
      auth = std::make_unique<PacketAuthenticator>(loadKeyFile("--key-file", o.key_file));
    }
    BridgeLink link;
    link.session = std::make_unique<DeviceLinkSession>(auth.get(), o.link);
    SimulatedBridgeRobot robot(o.robot, o.hand, o.motion, o.rate_hz,
                               app::parsePose("start-pose", o.start_pose));
    if (o.realtime) {
      const RealtimeStatus rt = enableRealtime(70, true);
      if (!rt.warnings.empty()) std::cerr << "haptictwin-device-sim: warning: " << rt.warnings;
    }
    const std::atomic<bool>& stop = app::installStopSignals();
    std::cout << "haptictwin-device-sim: listening on " << socket.getLocalEndpoint().toString()
              << ", " << o.rate_hz << " Hz" << (auth ? ", key required" : "") << ", receive buffer "
              << socket.getReceiveBufferSize() << " bytes (drain bound " << socket.getDrainBound()
              << ")" << std::endl;

    FaultInjector faults(o.faults, robot, auth.get(), o.link);
    BridgeConfig config;
    config.rate_hz = o.rate_hz;
    config.duration_s = o.duration_s;
    config.setpoint_timeout_s = o.setpoint_timeout_s;
    config.exit_on_stop = o.exit_on_stop;
    config.sensor_reports = o.sensor_reports;
    const BridgeRun run = runBridge(socket, link, robot, config, stop, &faults);
    LinkSessionStats total = faults.getCounts().link_before_restarts;
    total += link.session->getStats();
    printSummary(run, faults.getCounts(), total, faults, socket.getNumKernelDrops());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-device-sim: " << app::describeFailure(e) << "\n";
    return 2;
  }
}
