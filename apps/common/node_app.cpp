#include "node_app.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/link_report.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/session_writer.hpp"
#include "haptictwin/node/simulated_haptic_device.hpp"
#include "haptictwin/node/udp_haptic_device.hpp"
#include "haptictwin/util/sha256.hpp"
#include "option_tables_node.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

po::options_description describeNode(NodeOptions& o) {
  po::options_description session("Session");
  session.add_options()("device", po::value(&o.device)->default_value(o.device),
                        "the haptic robot: simulated (in process) or udp:HOST:PORT (a device "
                        "process, docs/protocol.md)")(
      "key-file", po::value(&o.key_file),
      (std::string("pre-shared key file (hex, mode 600; make one with ") + kMakeKeyCommand +
       "): authenticate every datagram; the device needs the same (docs/protocol.md)")
          .c_str())(
      "bind", po::value(&o.bind)->default_value(o.bind),
      "the node's UDP address HOST:PORT; loopback unless given (docs/node.md, \"The link\")")(
      "duration", withRange(o.duration_s, "duration"),
      "stop after this much twin time (s): duration * rate twin steps; 0: run until SIGINT or "
      "SIGTERM")("output", po::value(&o.output)->default_value(o.output),
                 "trajectory CSV; <stem>.json and <stem>.wrench.csv are written beside it")(
      "realtime", po::value(&o.realtime)->default_value(o.realtime),
      "ask for SCHED_FIFO and mlockall (a warning when refused)")(
      "priority", countOption(o.priority, "priority", 1, 99), "SCHED_FIFO priority")(
      "ring", countOption(o.ring_records, "ring", kMinRingRecords, kMaxRingRecords),
      "recording ring buffer between the loop and the writer (records)");
  po::options_description model("Robot model");
  po::options_description twin("Twin parameters and placement");
  addTwinOptions(model, twin, o.twin);
  addOptions(session, nodeLoopTable(), o.node);
  po::options_description sensor("Sensor conditioning (before the twin)");
  addOptions(sensor, nodeSensorTable(), o.node);
  po::options_description safety("Safety");
  addOptions(safety, nodeSafetyTable(), o.node);
  po::options_description sim("In-process simulated device (--device simulated)");
  addOptions(sim, hapticRobotTable(), o.robot);
  addOptions(sim, operatorTable(), o.hand);
  using N = NodeOptions;
  static const OptionTable<N> release = {
      releaseEntry<N>(&N::release, "release", "time the hand lets go of the handle")};
  addOptions(sim, release, o);
  addOptions(sim, handMotionTable(), o.motion);
  sim.add_options()("sim-start-offset",
                    po::value(&o.sim_start_offset)->default_value(o.sim_start_offset),
                    "the simulated flange starts at the twin's pose plus x,y,z (m),roll,pitch,yaw "
                    "(rad)");
  po::options_description views("Views (docs/visual.md)");
  addViewOptions(views, o.view);
  po::options_description all;
  all.add(session).add(model).add(twin).add(sensor).add(safety).add(sim).add(views);
  return all;
}

bool parseNodeOptions(int argc, const char* const* argv, NodeOptions& o, std::ostream& out) {
  po::options_description desc = describeNode(o);
  po::variables_map vm;
  if (!parseAppOptions(argc, argv, desc,
                       "INI-style config file (key = value, as the long options); the command "
                       "line wins",
                       "haptictwin-node: the twin in real time against a haptic robot "
                       "(docs/node.md)\n",
                       "", "", vm, out)) {
    return false;
  }
  for (const auto& [key, value] : vm) {
    if (value.defaulted() || key == "help") continue;
    std::ostringstream text;
    if (const auto* s = boost::any_cast<std::string>(&value.value())) {
      text << *s;
    } else if (const auto* d = boost::any_cast<double>(&value.value())) {
      text << formatDefault(*d);
    } else if (const auto* v = boost::any_cast<std::vector<std::string>>(&value.value())) {
      for (std::size_t i = 0; i < v->size(); ++i) text << (i ? "; " : "") << (*v)[i];
    } else {
      text << "(set)";
    }
    o.settings[key] = text.str();
  }
  if (o.motion.target == "waypoints" && o.motion.waypoints.empty()) {
    o.motion.waypoints = defaultDeviceWaypoints();
  }
  o.hand.release_time_s = releaseTimeIn(o.release, o.duration_s);
  o.robot.validate();
  o.hand.validate();
  o.node.validate(optionNamer(nodeParameterTable()));  // errors name the options typed
  if (o.device != "simulated" && o.device.rfind("udp:", 0) != 0) {
    throw std::invalid_argument("--device: " + quoteInput(o.device) +
                                " (known: simulated, udp:HOST:PORT)");
  }
  if (!o.key_file.empty() && o.device == "simulated") {
    throw std::invalid_argument(
        "--key-file authenticates the UDP link: give --device "
        "udp:HOST:PORT, or leave the key out");
  }
  // Checked before the session, so a bad path never costs a ramp, a tare and a session.
  const std::filesystem::path out_path(o.output);
  if (o.output.empty() || !out_path.has_filename() || std::filesystem::is_directory(out_path)) {
    throw std::invalid_argument("--output: " + quoteInput(o.output, kMaxQuotedPathBytes) +
                                " must name a CSV file, not a directory");
  }
  const std::filesystem::path out_dir = out_path.has_parent_path() ? out_path.parent_path() : ".";
  if (!std::filesystem::is_directory(out_dir)) {
    throw std::invalid_argument("--output: directory " +
                                quoteInput(out_dir.string(), kMaxQuotedPathBytes) +
                                " does not exist");
  }
  if (o.node.sensor.max_force_N > o.twin.params.max_force_N ||
      o.node.sensor.max_moment_Nm > o.twin.params.max_moment_Nm) {
    throw std::invalid_argument("--saturate-force/--saturate-moment (" +
                                formatDefault(o.node.sensor.max_force_N) + " N, " +
                                formatDefault(o.node.sensor.max_moment_Nm) +
                                " N m) must not exceed the twin's --max-force/--max-moment (" +
                                formatDefault(o.twin.params.max_force_N) + " N, " +
                                formatDefault(o.twin.params.max_moment_Nm) +
                                " N m): the twin would refuse what the conditioner passes");
  }
  if (1.0 / o.node.rate_hz > o.twin.params.max_dt_s) {
    throw std::invalid_argument("--rate: " + formatDefault(o.node.rate_hz) +
                                " Hz is a step longer than the twin's max_dt");
  }
  return true;
}

NodeRunResult runNode(const NodeOptions& o, const std::atomic<bool>& stop, std::ostream& out) {
  NodeRunResult result;
  const double dt = 1.0 / o.node.rate_hz;
  BuiltTwin built = makeTwin(o.twin, dt, "--rate");
  const LoadedModel& loaded = built.loaded;
  Twin& twin = built.twin;
  countRealtimeSteps(o.duration_s, o.node.rate_hz);  // refused here, not in the loop's thread

  std::unique_ptr<HapticDevice> device;
  if (o.device == "simulated") {
    Eigen::Isometry3d X_HF_start = twin.getX_HF_setpoint();
    const Eigen::Isometry3d offset = parsePose("sim-start-offset", o.sim_start_offset);
    X_HF_start.translation() += offset.translation();
    X_HF_start.linear() = offset.linear() * X_HF_start.linear();
    auto sim = std::make_unique<SimulatedHapticDevice>(SimulatedStation(
        o.robot, o.hand, makeHandTarget(o.motion, Eigen::Isometry3d::Identity()), dt, X_HF_start));
    sim->setSensorReports(o.node.sensor.reports);
    device = std::move(sim);
  } else {
    const HostPort device_at = parseHostPort("device", o.device.substr(4));
    const HostPort bind_at = parseHostPort("bind", o.bind);
    std::unique_ptr<PresharedKey> key;
    if (!o.key_file.empty())
      key = std::make_unique<PresharedKey>(loadKeyFile("--key-file", o.key_file));
    NodeLinkConfig link;
    link.reconnect_timeout_s = o.node.resolved().reconnect_timeout_s;
    device = std::make_unique<UdpHapticDevice>(device_at.host, device_at.port, bind_at.host,
                                               bind_at.port, key.get(), link);
  }

  const std::string stem = stemOf(o.output);
  const std::string wrench_log = stem + ".wrench.csv", sidecar = stem + ".json";
  SessionWriter writer(twin, o.output, wrench_log, dt, o.ring_records);
  writer.sampleFeltMassWith(makeSimbodyEngine(loaded.model, o.twin.params));  // the same M and J
  HapticNode node(twin, *device, o.node, &writer.getRing());
  std::unique_ptr<TwinViewer> viewer = openViewer(
      o.twin.model, loaded.model, o.view, "haptictwin-node: " + loaded.model->getRobotName(), out);
  if (viewer) node.setViewOutput(&viewer->getBuffer());
  CycleStats stats(static_cast<std::int64_t>(std::llround(1e9 * dt)));

  RealtimeStatus rt;
  std::atomic<bool> loop_done{false};
  writer.start();
  // The loop runs on its own thread, so that only it gets SCHED_FIFO and locked memory.
  std::thread loop([&] {
    if (o.realtime) {
      rt = enableRealtime(o.priority, true);
      // Said now, before the loop starts, not when the session ends.
      if (!rt.warnings.empty()) std::cerr << "haptictwin-node: warning: " << rt.warnings;
    }
    runRealtime(node, stop, o.duration_s, stats);
    loop_done = true;
  });
  loop.join();
  if (viewer) {
    std::this_thread::sleep_for(std::chrono::duration<double>(o.view.hold_s));
    viewer->stop();
  }

  const NodeCounters& c = node.getCounters();
  result.counters = c;
  result.final_state = node.getState();
  result.link = device->getLinkStats();
  result.cycles = stats.getNumCycles();
  result.deadline_misses = stats.getNumDeadlineMisses();
  result.jitter_p999_us =
      static_cast<double>(stats.getPeriodJitter().calcPercentile_ns(0.999)) * 1e-3;
  std::string connect_failure;  // why no usable sample came within the connect timeout
  if (node.hasConnectTimedOut()) {
    connect_failure = "no usable sample from " + std::string(device->getName()) + " within " +
                      formatDefault(o.node.connect_timeout_s) + " s (--connect-timeout)";
    if (const auto* udp = dynamic_cast<const UdpHapticDevice*>(device.get())) {
      const std::string why = udp->describeConnectFailure();
      if (!why.empty()) connect_failure += ": " + why;
    }
  }
  if (node.hasConnectTimedOut() && !node.hasLostDevice()) {
    writer.abandon();  // nothing rendered: nothing worth keeping
    result.exit_code = 1;
    result.error = connect_failure;
    out << "haptictwin-node: " << result.error << "\n";
    return result;
  }
  result.rows_written = writer.finish();
  if (node.getRenderingStart_s() >= 0.0) {
    node.setWallTime(node.getElapsed_s() - node.getRenderingStart_s());
  }

  std::ostringstream node_json;
  const DeviceLinkStats& l = result.link;
  const SensorConditioner& sc = node.getConditioner();
  const SetpointLimiter& lim = node.getLimiter();
  const NodeParameters& used = node.getParameters();  // the derived bounds resolved
  node_json.precision(17);
  node_json << "  \"node\": {\"device\": " << quoteJson(device->getName())
            << ", \"rate_hz\": " << o.node.rate_hz
            << ", \"sensor_reports\": " << quoteJson(toString(o.node.sensor.reports))
            << ", \"max_tracking_lag_s\": " << used.max_tracking_lag_s
            << ", \"max_pose_jump_m\": " << used.max_pose_jump_m
            << ", \"max_pose_jump_rad\": " << used.max_pose_jump_rad
            << ", \"reconnect_timeout_s\": " << used.reconnect_timeout_s
            << ", \"device_lost\": " << (node.hasLostDevice() ? "true" : "false")
            << ", \"sched_fifo\": " << (rt.fifo ? "true" : "false")
            << ", \"mlockall\": " << (rt.locked ? "true" : "false") << ", \"cycles\": " << c.cycles
            << ", \"rendering_cycles\": " << c.rendering_cycles
            << ", \"rows_written\": " << result.rows_written
            << ", \"records_dropped\": " << c.records_dropped
            << ", \"connect_cycles\": " << c.connect_cycles
            << ", \"ramp_cycles\": " << c.ramp_cycles << ", \"tare_cycles\": " << c.tare_cycles
            << ", \"frozen_cycles\": " << c.frozen_cycles << ", \"freezes\": " << c.freezes
            << ", \"startup_restarts\": " << c.startup_restarts
            << ", \"device_restarts\": " << c.device_restarts
            << ", \"pose_jumps\": " << c.pose_jumps << ", \"watchdog_trips\": " << c.watchdog_trips
            << ", \"sensor_expired\": " << c.sensor_expired
            << ", \"device_stops\": " << c.device_stops << ", \"engine_failures\": "
            << c.engine_failures
            // A freeze or a restart stopped the twin; a wrench log cannot express that.
            << ", \"replay_exact\": "
            << (c.freezes + c.device_restarts + c.pose_jumps == 0 ? "true" : "false")
            << ", \"bias\": [";
  for (int k = 0; k < 6; ++k) node_json << (k ? ", " : "") << sc.getBias()[k];
  node_json << "], \"sensor\": {\"not_finite\": " << sc.getNumRejectedNotFinite()
            << ", \"absurd\": " << sc.getNumRejectedAbsurd()
            << ", \"saturated\": " << sc.getNumSaturated()
            << ", \"tare_restarts\": " << sc.getNumTareRestarts()
            << "}, \"setpoint_limits\": {\"step_limited\": " << lim.getNumStepLimited()
            << ", \"speed_limited\": " << lim.getNumSpeedLimited()
            << ", \"rejected\": " << lim.getNumRejected()
            << "}, \"link\": {\"received\": " << l.received << ", \"rejected\": " << l.rejected
            << ", \"duplicates\": " << l.duplicates << ", \"stale\": " << l.stale
            << ", \"lost\": " << l.lost << ", \"foreign\": " << l.foreign
            << ", \"sent\": " << l.sent << ", \"send_errors\": " << l.send_errors
            << ", \"rejected_total\": " << l.rejects.total()
            << ", \"sessions_started\": " << l.sessions_started
            << ", \"sessions_ended\": " << l.sessions_ended << ", \"hellos\": " << l.hellos
            << ", \"hello_send_errors\": " << l.hello_send_errors
            << ", \"reconnects\": " << l.reconnects << ", \"drain_limited\": " << l.drain_limited
            << ", \"kernel_drops\": " << l.kernel_drops
            << ", \"receive_buffer_bytes\": " << l.receive_buffer_bytes
            << ", \"drain_bound\": " << l.drain_bound << ", \"rejected_by_reason\": ";
  // The flat numbers first (tools read them as a flat object), then the reasons.
  printMalformedJson(node_json, l.rejects);
  node_json << ", \"rejects\": ";
  printRejectsJson(node_json, l.rejects);
  node_json << ", \"refusals\": ";
  printRefusalsJson(node_json, l.refusals);
  std::ostringstream reasons;
  printRejects(reasons, l.rejects);
  reasons << "; refusals from the device: ";
  printRefusals(reasons, l.refusals);
  std::string round_trip;
  if (const auto* udp = dynamic_cast<const UdpHapticDevice*>(device.get())) {
    const DurationHistogram& rtt = udp->getRoundTrip();
    node_json << ", \"round_trip\": {\"count\": " << rtt.getCount()
              << ", \"p50_us\": " << static_cast<double>(rtt.calcPercentile_ns(0.5)) * 1e-3
              << ", \"p99_us\": " << static_cast<double>(rtt.calcPercentile_ns(0.99)) * 1e-3
              << ", \"max_us\": " << static_cast<double>(rtt.getMax_ns()) * 1e-3 << "}";
    std::ostringstream text;
    text << "; round trip p50 " << static_cast<double>(rtt.calcPercentile_ns(0.5)) * 1e-3
         << " us, p99 " << static_cast<double>(rtt.calcPercentile_ns(0.99)) * 1e-3 << " us";
    round_trip = text.str();
  }
  node_json << "}, \"timing\": ";
  stats.printJson(node_json);
  node_json << "}";

  SessionSummary summary = node.getSummary();
  summary.mergeFeltMass(writer.getFeltMassRange());  // sampled by the writer thread
  Sidecar info;
  info.job = stem;
  info.defined_at = "haptictwin-node command line";
  const ModelOptions& mo = o.twin.model;
  info.model_file = mo.urdf.empty() ? "builtin:" + mo.builtin : mo.urdf;
  info.model_sha256 =
      mo.urdf.empty() ? sha256Hex(getBuiltinModel(mo.builtin).urdf) : sha256HexOfFile(mo.urdf);
  info.input = wrench_log;
  info.input_sha256 = sha256HexOfFile(wrench_log);
  info.input_kind = "wrench-log";
  info.interpolation = "hold";
  info.dt_s = dt;
  info.q0 = loaded.q0;
  info.params = o.twin.params;
  info.X_HR = o.twin.X_HR;
  info.X_EF = o.twin.X_EF;
  info.settings = o.settings;
  info.outputs = {o.output, wrench_log, sidecar};
  writeFileAtomically(
      sidecar, [&](std::ostream& s) { writeSidecarJson(s, info, summary, node_json.str()); });

  out << "haptictwin-node: " << device->getName() << ", " << c.rendering_cycles
      << " twin steps recorded to " << o.output << " (" << result.rows_written
      << " rows + the initial one), " << wrench_log << ", " << sidecar << "\n"
      << "  states: " << c.connect_cycles << " connecting, " << c.ramp_cycles << " ramping, "
      << c.tare_cycles << " taring, " << c.rendering_cycles << " rendering, " << c.frozen_cycles
      << " frozen cycles; " << c.freezes << " freezes (" << c.watchdog_trips << " watchdog, "
      << c.sensor_expired << " sensor, " << c.device_stops << " device, " << c.engine_failures
      << " engine); " << c.startup_restarts << " start-up restarts, " << c.device_restarts
      << " device restarts, " << c.pose_jumps << " pose jumps\n"
      << "  sensor: bias [" << sc.getBias().transpose() << "], " << sc.getNumRejectedNotFinite()
      << " not finite, " << sc.getNumRejectedAbsurd() << " absurd, " << sc.getNumSaturated()
      << " saturated; setpoint limits acted " << lim.getNumStepLimited() << " (step) + "
      << lim.getNumSpeedLimited() << " (speed) times\n"
      << "  link: " << l.received << " samples, " << l.lost << " lost, " << l.sent
      << " setpoints sent" << round_trip << "; " << l.sessions_started << " sessions, " << l.hellos
      << " hellos (" << l.hello_send_errors << " not sent), " << l.reconnects
      << " reconnects\n  rejected: " << reasons.str() << "; " << l.drain_limited
      << " cycles at the drain bound (" << l.drain_bound << " datagrams, receive buffer "
      << l.receive_buffer_bytes << " bytes), " << l.kernel_drops << " kernel drops\n  timing: ";
  stats.printText(out);
  out << "  real-time: SCHED_FIFO " << (rt.fifo ? "yes" : "no") << ", mlockall "
      << (rt.locked ? "yes" : "no") << "\n  ";
  summary.printFeltMassText(out);
  if (node.hasLostDevice()) {
    // The recording up to the loss is published and valid; the run still did not do what was
    // asked, so it fails.
    result.exit_code = 1;
    result.error = "the device was lost after " + std::to_string(c.rendering_cycles) +
                   " twin steps, the session so far is recorded: " + connect_failure;
    out << "haptictwin-node: " << result.error << "\n";
  }
  return result;
}

}  // namespace haptictwin::app
