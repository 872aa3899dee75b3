// haptictwin-device-sim: the reference device-side process of the UDP bridge (docs/protocol.md),
// and the template for a bridge to a real robot. It serves a simulated haptic robot (and a
// simulated operator who grips the handle once the node renders) to one haptictwin-node.
//
// A bridge has the same four parts, once per robot period (main's loop):
//   1. receiveDatagrams(): every pending datagram goes through one DeviceLinkSession, which binds
//      one node (Hello, Welcome, first Setpoint), answers the handshake and refuses the rest; only
//      the bound session's setpoints reach the robot.
//   2. the bridge's own setpoint watchdog: no setpoint for --setpoint-timeout -> hold still.
//   3. the robot's period: here SimulatedStation::step(); in a bridge, the driver's call.
//   4. sendSample(): one SensorPacket per period, only to the bound node.
// To write a bridge, keep 1, 2 and 4 and replace SimulatedStation by the driver. The fault
// injection (Faults, for the tests) is not part of the template.
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include <boost/program_options.hpp>

#include "app_options.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/node/link_report.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/simulated_station.hpp"
#include "haptictwin/node/udp_socket.hpp"
#include "option_tables.hpp"
#include "simulation_options.hpp"

namespace po = boost::program_options;
using namespace haptictwin;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

struct Faults {
  double loss = 0.0, duplicate = 0.0, reorder = 0.0, malformed = 0.0;  // probabilities per packet
  double outage_at_s = -1.0, outage_for_s = 0.0;  // s since the grip: no samples sent
  double restart_at_s = -1.0;  // s since the grip: forget the session, as a process restart
  std::string restart_offset = "0,0,0,0,0,0";  // where the robot is after the restart
  Eigen::Isometry3d restart_offset_X = Eigen::Isometry3d::Identity();  // restart_offset, parsed
  unsigned seed = 7;
};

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

// The robot: here the simulated one, in a bridge the driver's connection.
SimulatedStation makeStation(const Options& o, const Eigen::Isometry3d& X_HF) {
  return SimulatedStation(o.robot, o.hand,
                          app::makeHandTarget(o.motion, Eigen::Isometry3d::Identity()),
                          1.0 / o.rate_hz, X_HF);
}

// What the bridge counts (the link's own counters are in DeviceLinkSession::getStats()).
struct Counts {
  std::uint64_t samples_sent = 0, lost = 0, duplicated = 0, reordered = 0, malformed = 0;
  std::uint64_t outage_skipped = 0, restarts = 0;
  LinkSessionStats link_before_restarts;  // counters of the sessions a restart forgot
};

// The link's state as the bridge sees it: the session, the last accepted setpoint and when.
struct Link {
  std::unique_ptr<DeviceLinkSession> session;
  SetpointPacket setpoint;
  std::int64_t last_setpoint_ns = -1;
  bool stopping = false;  // the node said it stops
};

// Part 1: every pending datagram through the session, at most a full queue per period (a flood
// cannot stretch the period; the bound node's newest setpoint is the one used). Replies
// (Welcome, Refuse) go to the datagram's sender; accepted setpoints to the robot.
template <class Batch>
void receiveDatagrams(UdpSocket& socket, Batch& batch, Link& link, SimulatedStation& station,
                      DeviceCommand& command, std::int64_t now) {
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
                command.state = static_cast<NodeState>(link.setpoint.node_state);
                command.X_HF_setpoint = link.setpoint.X_HF_setpoint;
                station.applyCommand(command);
              });
}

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

// Network faults for the tests, applied to each encoded sample: loss, duplicates, reordering and
// malformed datagrams, at the probabilities of Faults.
class FaultyLink {
 public:
  explicit FaultyLink(const Faults& f) : f_(f), rng_(f.seed) {}
  /// Sends the sample in buf[0, len) to `to`, or not, or changed, or twice, or later.
  void send(UdpSocket& socket, const UdpEndpoint& to, std::uint8_t* buf, std::size_t len,
            Counts& n) {
    if (uniform_(rng_) < f_.loss) {
      ++n.lost;
      return;
    }
    if (uniform_(rng_) < f_.malformed) len = corrupt(buf, len, n.malformed++);
    if (held_len_ == 0 && uniform_(rng_) < f_.reorder) {
      std::copy(buf, buf + len, held_.begin());  // sent after the next one
      held_len_ = len;
      ++n.reordered;
      return;
    }
    const std::int64_t before_send = monotonicNow_ns();
    socket.sendTo(to, buf, len);
    const std::int64_t after_send = monotonicNow_ns();
    if (n.outage_skipped > 0 && outage_gap_max_s < 0.0) {
      // The first sample after the outage: how far apart it and the last one before it were
      // sent (s), bracketed by the clock readings around each send (tests measure against it).
      outage_gap_min_s = static_cast<double>(before_send - last_after_send_ns_) * 1e-9;
      outage_gap_max_s = static_cast<double>(after_send - last_before_send_ns_) * 1e-9;
    }
    last_before_send_ns_ = before_send;
    last_after_send_ns_ = after_send;
    ++n.samples_sent;
    if (uniform_(rng_) < f_.duplicate) {
      socket.sendTo(to, buf, len);
      ++n.duplicated;
    }
    if (held_len_ > 0) {
      socket.sendTo(to, held_.data(), held_len_);
      held_len_ = 0;
    }
  }
  /// True once, at --restart-at s after the grip.
  bool restartDue(const SimulatedStation& station) {
    if (restarted_ || f_.restart_at_s < 0.0 || !station.isGripped() ||
        station.getHandTime_s() < f_.restart_at_s) {
      return false;
    }
    restarted_ = true;
    held_len_ = 0;  // a restarted process holds nothing back
    return true;
  }
  /// True (and counted) while the sensor outage withholds samples.
  bool inOutage(const SimulatedStation& station, Counts& n) const {
    const double t = station.getHandTime_s();
    const bool out = station.isGripped() && f_.outage_at_s >= 0.0 && t >= f_.outage_at_s &&
                     t < f_.outage_at_s + f_.outage_for_s;
    if (out) ++n.outage_skipped;
    return out;
  }

  double outage_gap_min_s = -1.0, outage_gap_max_s = -1.0;

 private:
  Faults f_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::array<std::uint8_t, kMaxPacketSize> held_{};
  std::size_t held_len_ = 0;
  std::int64_t last_before_send_ns_ = 0, last_after_send_ns_ = 0;
  bool restarted_ = false;
};

// The --restart-at fault: as a process restart, a new session object (no binding, sequences
// from 1), no setpoint, the grip forgotten; the robot where it was, moved by --restart-offset.
void restartAsANewProcess(const Options& o, PacketAuthenticator* auth, Link& link,
                          std::optional<SimulatedStation>& station, DeviceCommand& command,
                          Counts& n) {
  const Eigen::Isometry3d& offset = o.faults.restart_offset_X;
  Eigen::Isometry3d X_HF = station->getX_HF();
  X_HF.translation() += offset.translation();
  X_HF.linear() = offset.linear() * X_HF.linear();
  n.link_before_restarts += link.session->getStats();  // what the restart forgets
  link = Link{};
  link.session = std::make_unique<DeviceLinkSession>(auth, o.link);
  command = DeviceCommand{};
  station.emplace(makeStation(o, X_HF));
  ++n.restarts;
}

// Part 2: the bridge's own watchdog. No setpoint for setpoint_timeout_s: hold still where the
// robot is, and say so (not ready) until setpoints come back. True while holding.
bool holdIfSilent(const Link& link, double setpoint_timeout_s, std::int64_t now,
                  DeviceCommand& command, SimulatedStation& station) {
  const bool holding =
      link.last_setpoint_ns >= 0 && (now - link.last_setpoint_ns) * 1e-9 > setpoint_timeout_s;
  if (holding) {
    command.state = NodeState::kConnecting;
    station.applyCommand(command);
  }
  return holding;
}

// Part 4: the robot's newest sample, to the bound node only (nothing while unbound).
// A real sensor reports either convention (haptictwin/wrench_sign.hpp); this one as told.
void sendSample(UdpSocket& socket, Link& link, const SimulatedStation& station,
                SensorReports reports, bool holding, std::int64_t now, FaultyLink& faults,
                Counts& n) {
  SensorPacket sample;
  sample.t_device_ns = now;
  sample.wrench_F_H = asReported(reports, station.getMeasuredWrench_F_H());
  sample.X_HF = station.getX_HF();
  sample.status = holding ? 0u : SensorPacket::kDeviceReady;  // honest: not following now
  std::array<std::uint8_t, kMaxPacketSize> out{};
  const std::size_t len = link.session->encodeSensor(sample, out.data(), out.size());
  if (len > 0) faults.send(socket, link.session->getNode(), out.data(), len, n);
}

void printSummary(const Counts& n, const LinkSessionStats& link, const FaultyLink& faults,
                  std::uint64_t kernel_drops, std::uint64_t skipped_cycles) {
  std::cout << "haptictwin-device-sim: " << n.samples_sent << " samples sent (" << n.lost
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
            << kernel_drops << " kernel drops (full queue); " << skipped_cycles
            << " cycles skipped by the clock" << std::endl;
  if (faults.outage_gap_max_s >= 0.0) {
    std::cout.precision(9);  // ns
    std::cout << "haptictwin-device-sim: the samples around the outage were sent "
              << faults.outage_gap_min_s << " to " << faults.outage_gap_max_s << " s apart"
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
    Link link;
    link.session = std::make_unique<DeviceLinkSession>(auth.get(), o.link);
    std::optional<SimulatedStation> station(
        makeStation(o, app::parsePose("start-pose", o.start_pose)));
    if (o.realtime) {
      const RealtimeStatus rt = enableRealtime(70, true);
      if (!rt.warnings.empty()) std::cerr << "haptictwin-device-sim: warning: " << rt.warnings;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "haptictwin-device-sim: listening on " << socket.getLocalEndpoint().toString()
              << ", " << o.rate_hz << " Hz" << (auth ? ", key required" : "") << ", receive buffer "
              << socket.getReceiveBufferSize() << " bytes (drain bound " << socket.getDrainBound()
              << ")" << std::endl;

    FaultyLink faults(o.faults);
    auto batch = std::make_unique<DatagramBatch<kMaxPacketSize + 1>>();  // once, not per period
    DeviceCommand command;
    Counts n;
    PeriodicClock clock(static_cast<std::int64_t>(1e9 / o.rate_hz));
    clock.start();
    const std::int64_t t0 = monotonicNow_ns();
    while (!g_stop && !(o.exit_on_stop && link.stopping) &&
           !(o.duration_s > 0.0 && (monotonicNow_ns() - t0) * 1e-9 > o.duration_s)) {
      clock.waitNext();
      const std::int64_t now = monotonicNow_ns();
      receiveDatagrams(socket, *batch, link, *station, command, now);  // part 1
      link.session->update(now);  // a silent node's binding ends after --session-timeout
      const bool holding =
          holdIfSilent(link, o.setpoint_timeout_s, now, command, *station);  // part 2
      station->step();  // part 3: the robot's period
      if (faults.restartDue(*station)) {
        restartAsANewProcess(o, auth.get(), link, station, command, n);
        continue;
      }
      if (link.session->isBound() && !faults.inOutage(*station, n)) {
        sendSample(socket, link, *station, o.sensor_reports, holding, now, faults, n);  // part 4
      }
    }
    LinkSessionStats total = n.link_before_restarts;
    total += link.session->getStats();
    printSummary(n, total, faults, socket.getNumKernelDrops(), clock.getNumSkipped());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-device-sim: " << e.what() << "\n";
    return 2;
  }
}
