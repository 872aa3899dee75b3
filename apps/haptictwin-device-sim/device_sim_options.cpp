#include "device_sim_options.hpp"

#include "app_options.hpp"
#include "command_line.hpp"
#include "haptictwin/io/host_port.hpp"
#include "option_tables_node.hpp"
#include "option_tables_session.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

namespace {

using D = DeviceSimOptions;

OptionTable<D> makeDeviceSimTable() {
  const OptionTable<DeviceLinkConfig> link = {numberEntry<DeviceLinkConfig>(
      "session-timeout", HT_MEMBER(DeviceLinkConfig, session_timeout_s), "s",
      "no valid setpoint for this long: the session ends and another node may bind")};
  OptionTable<D> t = {
      textEntry<D>("listen", HT_MEMBER(D, listen),
                   "HOST:PORT to receive setpoints on; loopback unless given (docs/node.md, "
                   "\"The link\")"),
      keyFileEntry<D>(HT_MEMBER(D, key_file)),
  };
  t = concat(t, project(link, &D::link));
  const OptionTable<D> more = {
      rateEntry<D>(HT_MEMBER(D, rate_hz), "one sensor sample and one robot step per cycle"),
      textEntry<D>("start-pose", HT_MEMBER(D, start_pose),
                   "the flange's pose in H at start: x,y,z (m),roll,pitch,yaw (rad); the default "
                   "is 3.3 cm from the built-in Panda twin's home flange pose",
                   checkPoseText),
      servedDurationEntry<D>(HT_MEMBER(D, duration_s), ""),
      realtimeEntry<D>(HT_MEMBER(D, realtime)),
      flagEntry<D>("exit-on-stop", HT_MEMBER(D, exit_on_stop),
                   "exit when the node reports that it is stopping"),
      numberEntry<D>("setpoint-timeout", HT_MEMBER(D, setpoint_timeout_s), "s",
                     "no setpoint for this long: the robot holds still (a bridge's own safety)"),
  };
  return concat(t, more);
}

OptionTable<Faults> makeFaultTable() {
  using F = Faults;
  return {
      numberEntry<F>("loss", HT_MEMBER(F, loss), kDimensionless,
                     "probability that a sample is not sent"),
      numberEntry<F>("duplicate", HT_MEMBER(F, duplicate), kDimensionless,
                     "probability that a sample is sent twice"),
      numberEntry<F>("reorder", HT_MEMBER(F, reorder), kDimensionless,
                     "probability that a sample is held back and sent after the next one"),
      numberEntry<F>("malformed", HT_MEMBER(F, malformed), kDimensionless,
                     "probability that a malformed datagram (size, version, NaN, magic in turn) "
                     "is sent instead"),
      numberEntry<F>(
          "outage-at", HT_MEMBER(F, outage_at_s), "s",
          "start of a sensor outage after the grip (after a --restart-at, the new grip), by "
          "the wall clock (< 0: none)"),
      numberEntry<F>("outage-for", HT_MEMBER(F, outage_for_s), "s", "length of the outage"),
      numberEntry<F>("restart-at", HT_MEMBER(F, restart_at_s), "s",
                     "after the grip, by the wall clock: forget the session, its sequences and "
                     "the grip, as a process restart (< 0: never)"),
      textEntry<F>("restart-offset", HT_MEMBER(F, restart_offset),
                   "the robot's pose after the restart, relative to where it was: x,y,z (m), "
                   "roll,pitch,yaw (rad) in H",
                   checkPoseText),
      countEntry<F, unsigned>("fault-seed", HT_MEMBER(F, seed), kDimensionless,
                              "seed of the faults", 0, ~0u),
  };
}

}  // namespace

const OptionTable<DeviceSimOptions>& deviceSimTable() {
  static const OptionTable<DeviceSimOptions> table = makeDeviceSimTable();
  return table;
}

const OptionTable<Faults>& faultTable() {
  static const OptionTable<Faults> table = makeFaultTable();
  return table;
}

po::options_description describeDeviceSim(DeviceSimOptions& o) {
  po::options_description general(
      "haptictwin-device-sim: a simulated haptic robot served over UDP (docs/protocol.md)");
  general.add_options()("help,h", "print this help");
  addOptions(general, deviceSimTable(), o);
  po::options_description sim("Simulated haptic robot");
  addOptions(sim, hapticRobotTable(), o.robot);
  static const OptionTable<D> reports = {sensorReportsEntry<D>(HT_MEMBER(D, sensor_reports))};
  addOptions(sim, reports, o);
  po::options_description op("Simulated operator: grips when the node starts rendering");
  addOptions(op, operatorTable(), o.hand);
  static const OptionTable<D> release = {
      releaseEntry<D>(HT_MEMBER(D, release), "time the hand lets go of the handle")};
  addOptions(op, release, o);
  addOptions(op, handMotionTable(), o.motion);
  po::options_description fault("Fault injection (tests)");
  addOptions(fault, faultTable(), o.faults);
  po::options_description all;
  all.add(general).add(sim).add(op).add(fault);
  return all;
}

bool parseDeviceSimOptions(int argc, const char* const* argv, DeviceSimOptions& o,
                           std::ostream& out) {
  const po::options_description all = describeDeviceSim(o);
  po::variables_map vm;
  parseCommandLine(argc, argv, all, vm);
  if (vm.count("help")) {
    out << all << "\n";
    return false;
  }
  notifyOptions(all, vm, {});
  checkOptions([&] { finishDeviceSimOptions(o); });
  return true;
}

void finishDeviceSimOptions(DeviceSimOptions& o) {
  parseHostPort("listen", o.listen);  // the text now; the address is resolved at the bind
  o.hand.release_time_s = releaseTimeIn(o.release, o.duration_s);
  o.robot.validate();
  o.hand.validate();
  if (o.motion.waypoints.empty() && o.motion.target == "waypoints") {
    o.motion.waypoints = defaultDeviceWaypoints();
  }
  o.faults.restart_offset_X = parsePose("restart-offset", o.faults.restart_offset);
}

}  // namespace haptictwin::app
