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
#include "fault_injection.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/node/link_report.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "option_tables.hpp"
#include "simulated_robot.hpp"
#include "simulation_options.hpp"
#include "stop_signals.hpp"

namespace po = boost::program_options;
using namespace haptictwin;

namespace {

struct Options {
  std::string listen = "127.0.0.1:47000", start_pose = "0.33,0.02,0.5,3.141592653589793,0,0";
  std::string key_file;
  double rate_hz = 1000.0, duration_s = 0.0;
  double setpoint_timeout_s = 0.05;
  DeviceLinkConfig link;
  bool exit_on_stop = false, realtime = true;
  HapticRobotParameters robot;
  OperatorParameters hand;  ///< its release_time_s: from `release`
  app::ReleaseTime release = app::ReleaseTime::never();
  app::HandMotionOptions motion;
  Faults faults;
  SensorReports sensor_reports = SensorReports::kApplied;  ///< what the simulated sensor reports
};

// Returns false when --help was printed. Throws on bad options (main reports them, exit 2).
bool parseOptions(int argc, char** argv, Options& o) {
  po::options_description general(
      "haptictwin-device-sim: a simulated haptic robot served over UDP (docs/protocol.md)");
  general.add_options()("help,h", "print this help")(
      "listen", po::value(&o.listen)->default_value(o.listen),
      "HOST:PORT to receive setpoints on; loopback unless given (docs/node.md, \"The link\")")(
      "key-file", po::value(&o.key_file),
      (std::string("pre-shared key file (hex, mode 600; make one with ") + kMakeKeyCommand +
       "): authenticate every datagram; the node needs the same (docs/protocol.md)")
          .c_str())(
      "session-timeout", app::withRange(o.link.session_timeout_s, "session-timeout"),
      "no valid setpoint for this long (s): the session ends and another node may bind")(
      "rate", app::withRange(o.rate_hz, "rate"), "sensor sample rate and robot step rate (Hz)")(
      "start-pose", po::value(&o.start_pose)->default_value(o.start_pose),
      "the flange's pose in H at start: x,y,z (m),roll,pitch,yaw (rad); the default is 3.3 cm "
      "from the built-in Panda twin's home flange pose")(
      "duration", app::withRange(o.duration_s, "duration"),
      "stop after this long (s); 0: on a signal")(
      "realtime", po::value(&o.realtime)->default_value(o.realtime),
      "ask for SCHED_FIFO (priority 70) and mlockall (a warning when refused)")(
      "exit-on-stop", po::bool_switch(&o.exit_on_stop),
      "exit when the node reports that it is stopping")(
      "setpoint-timeout", app::withRange(o.setpoint_timeout_s, "setpoint-timeout"),
      "no setpoint for this long (s): the robot holds still (a bridge's own safety)");
  po::options_description sim("Simulated haptic robot");
  app::addOptions(sim, app::hapticRobotTable(), o.robot);
  app::addSensorReportsOption(sim, o.sensor_reports);
  po::options_description op("Simulated operator: grips when the node starts rendering");
  app::addOptions(op, app::operatorTable(), o.hand);
  static const app::OptionTable<Options> release = {app::releaseEntry<Options>(
      &Options::release, "release", "time the hand lets go of the handle")};
  app::addOptions(op, release, o);
  app::addOptions(op, app::handMotionTable(), o.motion);
  Faults& f = o.faults;
  po::options_description fault("Fault injection (tests)");
  fault.add_options()("loss", app::withRange(f.loss, "loss"),
                      "probability that a sample is not sent")(
      "duplicate", app::withRange(f.duplicate, "duplicate"),
      "probability that a sample is sent twice")(
      "reorder", app::withRange(f.reorder, "reorder"),
      "probability that a sample is held back and sent after the next one")(
      "malformed", app::withRange(f.malformed, "malformed"),
      "probability that a malformed datagram (size, version, NaN, magic in turn) is sent "
      "instead")("outage-at", app::withRange(f.outage_at_s, "outage-at"),
                 "start of a sensor outage, s after the grip (< 0: none)")(
      "outage-for", app::withRange(f.outage_for_s, "outage-for"), "length of the outage (s)")(
      "restart-at", app::withRange(f.restart_at_s, "restart-at"),
      "s after the grip: forget the session, its sequences and the grip, as a process restart "
      "(< 0: never)")("restart-offset",
                      po::value(&f.restart_offset)->default_value(f.restart_offset),
                      "the robot's pose after the restart, relative to where it was: x,y,z (m), "
                      "roll,pitch,yaw (rad) in H")(
      "fault-seed", app::countOption(f.seed, "fault-seed", 0, ~0u), "seed of the faults");
  po::options_description all;
  all.add(general).add(sim).add(op).add(fault);
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, all), vm);
  if (vm.count("help")) {
    std::cout << all << "\n";
    return false;
  }
  po::notify(vm);
  o.hand.release_time_s = app::releaseTimeIn(o.release, o.duration_s);
  o.robot.validate();
  o.hand.validate();
  if (o.motion.waypoints.empty() && o.motion.target == "waypoints") {
    o.motion.waypoints = app::defaultDeviceWaypoints();
  }
  // Parsed (and refused) now, not at the restart inside the loop (parsePose allocates, throws).
  f.restart_offset_X = app::parsePose("restart-offset", f.restart_offset);
  return true;
}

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
    Options o;
    if (!parseOptions(argc, argv, o)) return 0;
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
    std::cerr << "haptictwin-device-sim: " << e.what() << "\n";
    return 2;
  }
}
