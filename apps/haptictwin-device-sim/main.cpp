// haptictwin-device-sim: the reference device-side process of the UDP bridge (docs/protocol.md).
// It serves a simulated haptic robot (and a simulated operator who grips the handle once the
// node renders) to haptictwin-node, and can inject network faults for tests. A bridge for a real
// robot has the same shape: replace SimulatedStation by the robot driver's calls.
#include <csignal>
#include <iostream>
#include <random>

#include <boost/program_options.hpp>

#include "app_options.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/protocol.hpp"
#include "haptictwin/node/simulated_station.hpp"
#include "haptictwin/node/udp_socket.hpp"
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
};

struct Counts {
  std::uint64_t samples_sent = 0, lost = 0, duplicated = 0, reordered = 0, malformed = 0;
  std::uint64_t outage_skipped = 0, setpoints = 0, setpoints_rejected = 0, setpoints_ignored = 0;
};

// Corrupts a valid packet in one of four ways, in turn.
std::size_t corrupt(std::uint8_t* buf, std::size_t len, std::uint64_t k) {
  switch (k % 4) {
    case 0:
      return len - 3;  // wrong size
    case 1:
      buf[4] = 2;
      return len;  // version 2
    case 2: {      // NaN in the wrench
      const std::uint64_t nan_bits = 0x7FF8000000000000ull;
      for (int i = 0; i < 8; ++i) buf[24 + i] = static_cast<std::uint8_t>(nan_bits >> (8 * i));
      return len;
    }
    default:
      buf[0] ^= 0xFF;
      return len;  // bad magic
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string listen = "127.0.0.1:47000", start_pose = "0.33,0.02,0.5,3.141592653589793,0,0";
  std::string sensor_bias = "0,0,0,0,0,0";
  double rate_hz = 1000.0, duration_s = 0.0, max_force = 1e300, max_moment = 1e300;
  double setpoint_timeout_s = 0.05;
  bool exit_on_stop = false, realtime = true;
  unsigned fault_seed = 7;
  HapticRobotParameters robot;
  SensorReports sensor_reports = SensorReports::kApplied;
  OperatorParameters hand;
  app::HandMotionOptions motion;
  Faults faults;
  try {
    po::options_description general(
        "haptictwin-device-sim: a simulated haptic robot served over "
        "UDP (docs/protocol.md)");
    general.add_options()("help,h", "print this help")(
        "listen", po::value(&listen)->default_value(listen), "HOST:PORT to receive setpoints on")(
        "rate", app::withRange(rate_hz, "rate"), "sensor sample rate and robot step rate (Hz)")(
        "start-pose", po::value(&start_pose)->default_value(start_pose),
        "the flange's pose in H at start: x,y,z (m),roll,pitch,yaw (rad); the default is 3.3 cm "
        "from the built-in Panda twin's home flange pose")(
        "duration", app::withRange(duration_s, "duration"),
        "stop after this long (s); 0: on a signal")(
        "realtime", po::value(&realtime)->default_value(realtime),
        "ask for SCHED_FIFO (priority 70) and mlockall (a warning when refused)")(
        "exit-on-stop", po::bool_switch(&exit_on_stop),
        "exit when the node reports that it is stopping")(
        "setpoint-timeout", app::withRange(setpoint_timeout_s, "setpoint-timeout"),
        "no setpoint for this long (s): the robot holds still (a bridge's own safety)")(
        "max-hand-force", app::withDefault(max_force), "force limit of the hand (N)")(
        "max-hand-moment", app::withDefault(max_moment), "moment limit of the hand (N m)");
    po::options_description sim("Simulated haptic robot");
    app::addSimulatedRobotOptions(sim, robot, sensor_bias);
    app::addSensorReportsOption(sim, sensor_reports);
    po::options_description op("Simulated operator: grips when the node starts rendering");
    app::addHandOptions(op, hand);
    app::addHandMotionOptions(op, motion);
    po::options_description fault("Fault injection (tests)");
    fault.add_options()("loss", app::withRange(faults.loss, "loss"),
                        "probability that a sample is not sent")(
        "duplicate", app::withRange(faults.duplicate, "duplicate"),
        "probability that a sample is sent twice")(
        "reorder", app::withRange(faults.reorder, "reorder"),
        "probability that a sample is held back and sent after the next one")(
        "malformed", app::withRange(faults.malformed, "malformed"),
        "probability that a malformed datagram (size, version, NaN, magic in turn) is sent "
        "instead")("outage-at", app::withRange(faults.outage_at_s, "outage-at"),
                   "start of a sensor outage, s after the grip (< 0: none)")(
        "outage-for", app::withRange(faults.outage_for_s, "outage-for"),
        "length of the outage (s)")(
        "fault-seed", app::countOption(fault_seed, "fault-seed", 0, ~0u), "seed of the faults");
    po::options_description all;
    all.add(general).add(sim).add(op).add(fault);
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, all), vm);
    if (vm.count("help")) {
      std::cout << all << "\n";
      return 0;
    }
    po::notify(vm);
    app::applySensorBias(sensor_bias, robot);
    robot.validate();
    hand.max_force_N = max_force;
    hand.max_moment_Nm = max_moment;
    hand.validate();
    if (motion.waypoints.empty() && motion.target == "waypoints") {
      motion.waypoints = app::defaultDeviceWaypoints();
    }

    const HostPort at = parseHostPort("listen", listen);
    UdpSocket socket = UdpSocket::bind(at.host, at.port);
    const double period_s = 1.0 / rate_hz;
    SimulatedStation station(robot, hand,
                             app::makeHandTarget(motion, Eigen::Isometry3d::Identity()), period_s,
                             app::parsePose("start-pose", start_pose));
    if (realtime) {
      const RealtimeStatus rt = enableRealtime(70, true);
      if (!rt.warnings.empty()) std::cerr << "haptictwin-device-sim: warning: " << rt.warnings;
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "haptictwin-device-sim: listening on " << listen << ", " << rate_hz << " Hz"
              << std::endl;

    std::mt19937_64 rng(fault_seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::array<std::uint8_t, kMaxPacketSize + 1> in{}, out{}, held{};
    std::size_t held_len = 0;
    SequenceFilter filter;
    SetpointPacket setpoint;
    SensorPacket sample;
    DeviceCommand command;
    Counts n;
    std::uint64_t sequence = 0, last_setpoint_seq = 0;
    std::int64_t last_setpoint_ns = -1;
    bool have_peer = false, stopping = false;
    std::int64_t last_before_send_ns = 0, last_after_send_ns = 0;
    double outage_gap_min_s = -1.0, outage_gap_max_s = -1.0;
    PeriodicClock clock(static_cast<std::int64_t>(1e9 * period_s));
    clock.start();
    const std::int64_t t0 = monotonicNow_ns();
    while (!g_stop && !(exit_on_stop && stopping) &&
           !(duration_s > 0.0 && (monotonicNow_ns() - t0) * 1e-9 > duration_s)) {
      clock.waitNext();
      const std::int64_t now = monotonicNow_ns();
      UdpEndpoint from;
      for (long len; (len = socket.receive(in.data(), in.size(), &from)) >= 0;) {
        if (decode(in.data(), static_cast<std::size_t>(len), setpoint) != DecodeStatus::kOk) {
          ++n.setpoints_rejected;
          continue;
        }
        if (!filter.accept(setpoint.sequence)) {
          ++n.setpoints_ignored;
          continue;
        }
        socket.setPeer(from);  // answer whoever sends valid setpoints
        have_peer = true;
        ++n.setpoints;
        last_setpoint_seq = setpoint.sequence;
        last_setpoint_ns = now;
        command.state = static_cast<NodeState>(setpoint.node_state);
        command.X_HF_setpoint = setpoint.X_HF_setpoint;
        station.applyCommand(command);
        stopping = command.state == NodeState::kStopping;
      }
      // The bridge's own watchdog: no setpoint for a while -> hold still where the robot is,
      // and say so (not ready) until setpoints come back.
      const bool holding =
          last_setpoint_ns >= 0 && (now - last_setpoint_ns) * 1e-9 > setpoint_timeout_s;
      if (holding) {
        command.state = NodeState::kConnecting;
        station.applyCommand(command);
      }
      station.step();
      if (!have_peer) continue;

      const double t_hand = station.getHandTime_s();
      if (station.isGripped() && faults.outage_at_s >= 0.0 && t_hand >= faults.outage_at_s &&
          t_hand < faults.outage_at_s + faults.outage_for_s) {
        ++n.outage_skipped;
        continue;
      }
      sample.sequence = ++sequence;
      sample.t_device_ns = now;
      sample.wrench_F_H = asReported(sensor_reports, station.getMeasuredWrench_F_H());
      sample.X_HF = station.getX_HF();
      sample.status = holding ? 0u : SensorPacket::kDeviceReady;
      sample.echo_sequence = last_setpoint_seq;
      std::size_t len = encode(sample, out.data(), out.size());
      if (uniform(rng) < faults.loss) {
        ++n.lost;
        continue;
      }
      if (uniform(rng) < faults.malformed) {
        len = corrupt(out.data(), len, n.malformed++);
      }
      if (held_len == 0 && uniform(rng) < faults.reorder) {
        held = out;  // sent after the next one
        held_len = len;
        ++n.reordered;
        continue;
      }
      const std::int64_t before_send = monotonicNow_ns();
      socket.send(out.data(), len);
      const std::int64_t after_send = monotonicNow_ns();
      if (n.outage_skipped > 0 && outage_gap_max_s < 0.0) {
        // The first sample after the outage: how far apart it and the last one before it were
        // sent (s), bracketed by the clock readings around each send (tests measure against it).
        outage_gap_min_s = static_cast<double>(before_send - last_after_send_ns) * 1e-9;
        outage_gap_max_s = static_cast<double>(after_send - last_before_send_ns) * 1e-9;
      }
      last_before_send_ns = before_send;
      last_after_send_ns = after_send;
      ++n.samples_sent;
      if (uniform(rng) < faults.duplicate) {
        socket.send(out.data(), len);
        ++n.duplicated;
      }
      if (held_len) {
        socket.send(held.data(), held_len);
        held_len = 0;
      }
    }
    std::cout << "haptictwin-device-sim: " << n.samples_sent << " samples sent (" << n.lost
              << " dropped, " << n.duplicated << " duplicated, " << n.reordered << " reordered, "
              << n.malformed << " malformed, " << n.outage_skipped << " withheld in the outage); "
              << n.setpoints << " setpoints used, " << n.setpoints_rejected << " rejected, "
              << n.setpoints_ignored << " out of order or duplicate; " << clock.getNumSkipped()
              << " cycles skipped by the clock" << std::endl;
    if (outage_gap_max_s >= 0.0) {
      std::cout.precision(9);  // ns
      std::cout << "haptictwin-device-sim: the samples around the outage were sent "
                << outage_gap_min_s << " to " << outage_gap_max_s << " s apart" << std::endl;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-device-sim: " << e.what() << "\n";
    return 2;
  }
}
