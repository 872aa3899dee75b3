// haptictwin-device-sim's options: its own (the socket, the key, the rate, the start pose, the
// session's end), the simulated robot, hand and motion from the shared tables (option_tables.hpp),
// and the fault injection (fault_injection.hpp), all from option tables (option_table.hpp).
#pragma once

#include <boost/program_options.hpp>
#include <ostream>
#include <string>

#include "fault_injection.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/wrench_sign.hpp"
#include "option_tables.hpp"
#include "simulation_options.hpp"

namespace haptictwin::app {

struct DeviceSimOptions {
  std::string listen = "127.0.0.1:47000";  ///< HOST:PORT to receive setpoints on
  /// The flange's pose in H at start: x,y,z (m), roll,pitch,yaw (rad).
  std::string start_pose = "0.33,0.02,0.5,3.141592653589793,0,0";
  std::string key_file;              ///< "" : no key, tagged datagrams are refused
  double rate_hz = 1000.0;           ///< sensor sample and robot step rate (Hz)
  double duration_s = 0.0;           ///< s; 0: until a signal
  double setpoint_timeout_s = 0.05;  ///< s without a setpoint: the robot holds still
  DeviceLinkConfig link;             ///< its session_timeout_s (s): --session-timeout
  bool exit_on_stop = false, realtime = true;
  HapticRobotParameters robot;
  OperatorParameters hand;  ///< its release_time_s: from `release`
  ReleaseTime release = ReleaseTime::never();
  HandMotionOptions motion;
  Faults faults;
  SensorReports sensor_reports = SensorReports::kApplied;  ///< what the simulated sensor reports
};

/// --listen ... --setpoint-timeout, --sensor-reports: the device process's own options.
const OptionTable<DeviceSimOptions>& deviceSimTable();
/// --loss ... --fault-seed (fault_injection.hpp; for the tests).
const OptionTable<Faults>& faultTable();

/// Every option of haptictwin-device-sim, writing into `o` (which must outlive the parse).
boost::program_options::options_description describeDeviceSim(DeviceSimOptions& o);

/// The parse (command_line.hpp): returns false when --help was printed to `out`. Throws
/// CommandLineError for a bad option (main reports it, exit 2).
bool parseDeviceSimOptions(int argc, const char* const* argv, DeviceSimOptions& o,
                           std::ostream& out);

/// After the parse: resolves the release in the duration, validates the robot and the hand,
/// gives the default waypoints, and parses the restart offset now (not at the restart inside the
/// loop: parsePose allocates and throws). Throws std::invalid_argument naming the option.
void finishDeviceSimOptions(DeviceSimOptions& o);

}  // namespace haptictwin::app
