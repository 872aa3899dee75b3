#include "node_app.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "batch_outputs.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/host_port.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/packet_auth.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/session_writer.hpp"
#include "haptictwin/node/simulated_haptic_device.hpp"
#include "haptictwin/node/udp_haptic_device.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "haptictwin/ros2/ros2_haptic_device.hpp"
#include "haptictwin/ros2/ros2_robot_description.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/util/sha256.hpp"
#include "node_reach_check.hpp"
#include "node_report.hpp"
#include "option_tables_node.hpp"
#include "option_tables_ros2.hpp"
#include "option_tables_session.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

const OptionTable<NodeOptions>& nodeSessionTable() {
  using N = NodeOptions;
  static const OptionTable<N> table = {
      textEntry<N>("device", HT_MEMBER(N, device),
                   (std::string("the haptic robot: simulated (in process), udp:HOST:PORT (a "
                                "device process, docs/protocol.md) or ") +
                    kRos2Device +
                    " (a ROS 2 participant over DDS, the --ros2-* options, "
                    "docs/ros2.md)")
                       .c_str()),
      keyFileEntry<N>(HT_MEMBER(N, key_file)),
      textEntry<N>("bind", HT_MEMBER(N, bind),
                   "the node's UDP address HOST:PORT; loopback unless given (docs/node.md, "
                   "\"The link\")"),
      servedDurationEntry<N>(HT_MEMBER(N, duration_s), " of twin time: duration * rate twin steps"),
      pathOrNameEntry<N>("output", HT_MEMBER(N, output),
                         "trajectory CSV; <stem>.json and <stem>.wrench.csv are written beside it"),
      realtimeEntry<N>(HT_MEMBER(N, realtime)),
      countEntry<N, int>("priority", HT_MEMBER(N, priority), kDimensionless, "SCHED_FIFO priority",
                         1, 99),
      countEntry<N, std::size_t>("ring", HT_MEMBER(N, ring_records), "records",
                                 "recording ring buffer between the loop and the writer",
                                 kMinRingRecords, kMaxRingRecords),
  };
  return table;
}

namespace {

/// One --help group of the node's options, its entries writing into NodeOptions.
struct NodeOptionGroup {
  const char* caption;
  OptionTable<NodeOptions> table;
};

// Every option of the node by --help group, in --help's order: one list, so that --help, the
// config files and the settings' read-back (nodeOptionTable) cannot disagree.
const std::vector<NodeOptionGroup>& nodeOptionGroups() {
  using N = NodeOptions;
  static const std::vector<NodeOptionGroup> groups = [] {
    const OptionTable<N> twin = project(twinOptionTable(), &N::twin);
    OptionTable<N> model, placement;
    for (const OptionEntry<N>& e : twin) {
      (findEntry(modelOptionTable(), e.key) ? model : placement).push_back(e);
    }
    const OptionTable<N> release = {
        releaseEntry<N>(&N::release, "release", "time the hand lets go of the handle")};
    const OptionTable<N> start = {textEntry<N>(
        "sim-start-offset", HT_MEMBER(N, sim_start_offset),
        "the simulated flange starts at the twin's pose plus x,y,z (m),roll,pitch,yaw (rad)",
        checkPoseText)};
    const OptionTable<N> sim = concat(concat(concat(concat(project(hapticRobotTable(), &N::robot),
                                                           project(operatorTable(), &N::hand)),
                                                    release),
                                             project(handMotionTable(), &N::motion)),
                                      start);
    return std::vector<NodeOptionGroup>{
        {"Session", concat(nodeSessionTable(), project(nodeLoopTable(), &N::node))},
        {"Robot model", model},
        {"Twin parameters and placement", placement},
        {"Sensor conditioning (before the twin)", project(nodeSensorTable(), &N::node)},
        {"Safety", project(nodeSafetyTable(), &N::node)},
        {"In-process simulated device (--device simulated)", sim},
        {"ROS 2 device (--device ros2)", project(ros2DeviceTable(), &N::ros2)},
        {"Haptic robot's model: the ROS 2 device's forward kinematics on joint states, and the "
         "reach check before the ramp, which runs when --haptic-robot is given or --device ros2 "
         "reads joint states (docs/fit.md)",
         concat(project(hapticRobotSpecTable(), &N::haptic_robot),
                project(ikSettingsTable(), &N::ik))},
        {"Views (docs/visual.md)", project(viewOptionTable(), &N::view)},
    };
  }();
  return groups;
}

}  // namespace

const OptionTable<NodeOptions>& nodeOptionTable() {
  static const OptionTable<NodeOptions> table = [] {
    OptionTable<NodeOptions> all;
    for (const NodeOptionGroup& g : nodeOptionGroups()) all = concat(all, g.table);
    return all;
  }();
  return table;
}

po::options_description describeNode(NodeOptions& o) {
  po::options_description all;
  for (const NodeOptionGroup& g : nodeOptionGroups()) {
    po::options_description group(g.caption);
    addOptions(group, g.table, o);
    all.add(group);
  }
  return all;
}

namespace {

// The checks of the node's options after the parse (one value against another, the device's
// address, the output's directory), with the defaults that depend on other options. Throws
// std::invalid_argument or ParameterError.
void checkNodeOptions(NodeOptions& o) {
  if (o.motion.target == "waypoints" && o.motion.waypoints.empty()) {
    o.motion.waypoints = defaultDeviceWaypoints();
  }
  o.hand.release_time_s = releaseTimeIn(o.release, o.duration_s);
  o.robot.validate();
  o.hand.validate();
  o.node.validate(optionNamer(nodeParameterTable()));  // errors name the options typed
  const bool udp = o.device.rfind("udp:", 0) == 0, ros2 = o.device == kRos2Device;
  if (o.device != "simulated" && !udp && !ros2) {
    throw std::invalid_argument("--device: " + quoteInput(o.device) +
                                " (known: simulated, udp:HOST:PORT, " + kRos2Device + ")");
  }
  if (udp) {  // the addresses' text now; they are resolved at the bind
    parseHostPort("device", o.device.substr(4));
    parseHostPort("bind", o.bind);
  }
  if (!o.key_file.empty() && !udp) {
    throw std::invalid_argument(
        ros2 ? "--key-file authenticates the UDP link, and DDS security is not HapticTwin's: "
               "leave the key out with --device ros2 and secure the ROS 2 network itself "
               "(docs/ros2.md)"
             : "--key-file authenticates the UDP link: give --device udp:HOST:PORT, or leave the "
               "key out");
  }
  if (ros2) {
    o.ros2.robot = o.haptic_robot;  // one model of the haptic robot: its FK and the reach check
    validateRos2Options(o.ros2);    // errors name the options
    // A bad ROS_DOMAIN_ID is refused now, naming it and --ros2-domain, before any file exists.
    try {
      resolveRos2DomainId(o.ros2.domain_id);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + "; or give --ros2-domain");
    }
  } else {
    for (const OptionEntry<Ros2DeviceConfig>& e : ros2DeviceTable()) {
      if (o.settings.count(e.key) != 0) {
        throw std::invalid_argument("--" + e.key + " configures the ROS 2 device: give --device " +
                                    kRos2Device + ", or leave it out (--device is " +
                                    quoteInput(o.device) + ")");
      }
    }
  }
  // Checked before the session, so a bad path never costs a ramp, a tare and a session.
  const std::filesystem::path out_path(o.output);
  if (o.output.empty() || !out_path.has_filename() || std::filesystem::is_directory(out_path)) {
    throw std::invalid_argument("--output: " + quoteInput(o.output, kMaxQuotedPathBytes) +
                                " must name a CSV file, not a directory");
  }
  if (o.node.sensor.max_force_N > o.twin.params.max_force_N ||
      o.node.sensor.max_moment_Nm > o.twin.params.max_moment_Nm) {
    throw std::invalid_argument("--saturate-force/--saturate-moment (" +
                                shortestText(o.node.sensor.max_force_N) + " N, " +
                                shortestText(o.node.sensor.max_moment_Nm) +
                                " N m) must not exceed the twin's --max-force/--max-moment (" +
                                shortestText(o.twin.params.max_force_N) + " N, " +
                                shortestText(o.twin.params.max_moment_Nm) +
                                " N m): the twin would refuse what the conditioner passes");
  }
  // The reach check's options act only when it runs.
  if (!reachCheckRobot(o)) {
    for (const auto& e : concat(project(hapticRobotSpecTable(), &NodeOptions::haptic_robot),
                                project(ikSettingsTable(), &NodeOptions::ik))) {
      if (o.settings.count(e.key)) {
        throw std::invalid_argument("--" + e.key +
                                    " without --haptic-robot: the reach check runs only with "
                                    "the haptic robot's model (--haptic-robot, or --device ros2 "
                                    "on joint states)");
      }
    }
  }
  if (1.0 / o.node.rate_hz > o.twin.params.max_dt_s) {
    throw std::invalid_argument("--rate: " + shortestText(o.node.rate_hz) + " Hz is a step of " +
                                shortestText(1.0 / o.node.rate_hz) +
                                " s, longer than the twin's longest step (" +
                                shortestText(o.twin.params.max_dt_s) + " s): give --rate " +
                                shortestText(1.0 / o.twin.params.max_dt_s) + " Hz or more");
  }
}

}  // namespace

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
  markGivenContactOptions(vm, o.twin.contact);
  // Each option given, as its table reads it back (one formatter of option values).
  const OptionTable<NodeOptions>& table = nodeOptionTable();
  for (const auto& given : vm) {
    const std::string& key = given.first;
    if (given.second.defaulted()) continue;
    const OptionEntry<NodeOptions>* e = findEntry(table, key);
    if (e == nullptr) {
      if (key == "config") o.settings[key] = given.second.as<std::string>();  // a path
      continue;  // --help, --list-models: no setting
    }
    if (e->kind == OptionKind::kList) {  // repeatable: each value as given, in order
      std::string text;
      for (const std::string& v : given.second.as<std::vector<std::string>>()) {
        text += (text.empty() ? "" : "; ") + v;
      }
      o.settings[key] = text;
    } else {
      o.settings[key] = e->get(o);
    }
  }
  checkOptions([&] { checkNodeOptions(o); });
  return true;
}

NodeRunResult runNode(const NodeOptions& o, const std::atomic<bool>& stop, std::ostream& out) {
  NodeRunResult result;
  const double dt = 1.0 / o.node.rate_hz;
  BuiltTwin built = makeTwin(o.twin, dt, "--rate");
  const LoadedModel& loaded = built.loaded;
  Twin& twin = built.twin;
  // Before the ramp, before any device or file: can the haptic robot reach where the twin is?
  if (const std::optional<HapticRobotSpec> robot = reachCheckRobot(o)) {
    const std::string reached = checkInitialReach(*robot, o.ik, twin.getX_HF_setpoint());
    out << "haptictwin-node: " << reached << "\n";
  }
  // Refused here, not in the loop's thread.
  const std::uint64_t steps = countRealtimeSteps(o.duration_s, o.node.rate_hz);
  try {  // once the options and the twin passed: nothing is created for a refused run
    createOutputDirectory(o.output);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--output: ") + e.what());
  }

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
  } else if (o.device == kRos2Device) {
    // The twin for viewers: its URDF scaled as the twin's chain is, its links placed in H.
    Ros2DeviceConfig ros2 = o.ros2;
    ros2.reconnect_timeout_s = o.node.resolved().reconnect_timeout_s;  // as the UDP link's
    // Its meshes as file:// URIs, found where the views find them (RViz2 cannot resolve a
    // path relative to a URDF file it never read).
    const RobotDescription description = makeRobotDescription(
        readModelUrdf(o.twin.model), loaded.model->getScale(), meshLookup(o.twin.model, o.view));
    for (const std::string& w : description.warnings)
      out << "haptictwin-node: warning: " << w << "\n";
    try {
      device = std::make_unique<Ros2HapticDevice>(ros2, loaded.model, description.urdf,
                                                  twin.getPlacement().X_HR);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(nameRos2Options(e.what()));  // the options, not the fields
    }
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
  SessionWriter writer(twin, o.output, wrench_log, dt, o.ring_records, built.contact != nullptr);
  writer.sampleFeltMassWith(makeSimbodyEngine(loaded.model, o.twin.params));  // the same M and J
  HapticNode node(twin, *device, o.node, &writer.getRing());
  if (built.contact) node.setContact(*built.contact);  // its summary's contact figures
  std::unique_ptr<TwinViewer> viewer = openViewer(
      o.twin.model, loaded.model, o.view, "haptictwin-node: " + loaded.model->getRobotName(), out,
      built.contact ? &built.contact->scene : nullptr);
  if (viewer) node.setViewOutput(&viewer->getBuffer());
  CycleStats stats(static_cast<std::int64_t>(std::llround(1e9 * dt)));

  RealtimeStatus rt;
  writer.start();
  // The loop runs on its own thread, so that only it gets SCHED_FIFO and locked memory. Its
  // allocations are counted over all its cycles (every state, not only the steps: none may
  // allocate), apart from the writer's and the view's threads, and per twin step.
  std::uint64_t loop_allocations = 0;
  std::thread loop([&] {
    if (o.realtime) {
      rt = enableRealtime(o.priority, true);
      // Said now, before the loop starts, not when the session ends.
      if (!rt.warnings.empty()) std::cerr << "haptictwin-node: warning: " << rt.warnings;
    }
    const std::uint64_t before = getThreadAllocationCount();
    runRealtimeCycles(node, stop, steps, stats);
    loop_allocations = getThreadAllocationCount() - before;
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
                      shortestText(o.node.connect_timeout_s) + " s (--connect-timeout)" +
                      describeStartFailures(node.getCounters());
    std::string why;
    if (const auto* udp = dynamic_cast<const UdpHapticDevice*>(device.get())) {
      why = udp->describeConnectFailure();
    } else if (const auto* ros2 = dynamic_cast<const Ros2HapticDevice*>(device.get())) {
      why = ros2->describeConnectFailure();
    }
    if (!why.empty()) connect_failure += ": " + why;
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

  NodeReport report = makeNodeReport(node, *device, stats, rt, result.rows_written);
  report.output = o.output;
  report.wrench_log = wrench_log;
  report.sidecar = sidecar;
  if (const auto* ros2 = dynamic_cast<const Ros2HapticDevice*>(device.get())) {
    report.ros2 = makeRos2Report(ros2->getDomainId());  // the domain its participant is on
  }

  SessionSummary summary = node.getSummary();
  summary.mergeFeltMass(writer.getFeltMassRange());  // sampled by the writer thread
  summary.setAllocations(loop_allocations);
  Sidecar info;
  info.job = stem;
  info.defined_at = "haptictwin-node command line";
  setModelSource(info, o.twin.model);
  info.input = wrench_log;
  info.input_sha256 = sha256HexOfFile(wrench_log);
  info.input_kind = "wrench-log";
  info.interpolation = "hold";
  info.dt_s = dt;
  info.q0 = loaded.q0;
  info.params = o.twin.params;
  info.X_HR = o.twin.X_HR;
  info.X_EF = o.twin.X_EF;
  setSceneSource(info, o.twin.contact, built.contact.get());
  info.settings = o.settings;
  info.outputs = {o.output, wrench_log, sidecar};
  writeFileAtomically(sidecar, [&](std::ostream& s) {
    writeSidecarJson(s, info, summary, {{"node", report.toJson()}});
  });

  report.printText(out);
  out << "  ";
  summary.printFeltMassText(out);
  out << "  ";
  summary.printAllocationText(out);
  if (summary.hasContact()) {
    out << "  ";
    summary.printContactText(out);
  }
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
