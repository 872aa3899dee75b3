// haptictwin-node (docs/node.md): the twin in real time against a haptic robot, in process
// (simulated), over the UDP bridge (docs/protocol.md) or as a ROS 2 participant (docs/ros2.md).
// Records the session as the batch tool does: <stem>.csv, <stem>.json, and <stem>.wrench.csv for a
// replay with haptictwin-batch.
#pragma once

#include <atomic>
#include <boost/program_options.hpp>
#include <ostream>
#include <string>

#include "app_options.hpp"
#include "haptictwin/node/haptic_node.hpp"
#include "haptictwin/ros2/ros2_device_config.hpp"
#include "option_table.hpp"
#include "option_tables.hpp"
#include "option_tables_fit.hpp"
#include "simulation_options.hpp"
#include "view_options.hpp"

namespace haptictwin::app {

/// Bounds of --ring (records): below kMinRingRecords (1 s at 1 kHz) a writer's stall drops
/// records; kMaxRingRecords (8.7 min at 1 kHz) keeps the ring at most 331 MB (a NodeRecord is
/// 632 bytes with the default kMaxJoints).
inline constexpr std::size_t kMinRingRecords = 1024;
inline constexpr std::size_t kMaxRingRecords = std::size_t{1} << 19;

/// --device's word for the ROS 2 device (docs/ros2.md).
inline constexpr const char* kRos2Device = "ros2";

struct NodeOptions {
  TwinOptions twin;
  NodeParameters node;
  /// "simulated" (in process), "udp:HOST:PORT" or "ros2".
  std::string device = "simulated";
  /// The node's UDP address (port 0: any). Loopback unless given: a node on a LAN interface
  /// is reachable by every host there (docs/node.md, "The link").
  std::string bind = "127.0.0.1:0";
  /// The pre-shared key's file (docs/protocol.md, "Key"); empty: no authentication.
  std::string key_file;
  double duration_s = 0.0;  ///< of twin time (s): duration * rate steps; 0: until SIGINT/SIGTERM
  std::string output = "haptictwin-node.csv";
  bool realtime = true;              ///< ask for SCHED_FIFO and mlockall
  int priority = 80;                 ///< SCHED_FIFO priority (1..99)
  std::size_t ring_records = 65536;  ///< recording ring between loop and writer (records)
  // The in-process simulated device.
  HapticRobotParameters robot;
  OperatorParameters hand;  ///< its release_time_s: from `release`, at parse
  ReleaseTime release = ReleaseTime::never();
  HandMotionOptions motion;
  /// Where the simulated flange starts, relative to the twin's initial flange pose (offsets
  /// x,y,z in H (m), roll,pitch,yaw about H's axes (rad)): the ramp brings it there.
  std::string sim_start_offset = "0.02,-0.02,0.03,0,0,0.05";
  /// The ROS 2 device (--device ros2): its --ros2-* options; its robot is haptic_robot
  /// (checkNodeOptions copies it).
  Ros2DeviceConfig ros2;
  /// The haptic robot's model (--haptic-robot*): the ROS 2 device's FK on joint states, and with
  /// `ik` the reach check before the ramp (docs/fit.md), done when --haptic-robot is given or
  /// with --device ros2 on joint states.
  HapticRobotSpec haptic_robot;
  IkSettings ik;
  ViewOptions view;
  /// Every option given (command line or --config), as its table reads it back: for the
  /// sidecar, and to tell which options were given.
  std::map<std::string, std::string> settings;
};

/// --device, --key-file, --bind, --duration (a served session's: 0 until a signal), --output,
/// --realtime, --priority, --ring.
const OptionTable<NodeOptions>& nodeSessionTable();

/// Every option of the node, as entries of NodeOptions (--help's groups in order): what
/// describeNode adds and what the sidecar's settings are read back with.
const OptionTable<NodeOptions>& nodeOptionTable();

/// Every option of the node, with units (for --help, config files and the option-table test).
boost::program_options::options_description describeNode(NodeOptions& o);

/// Parses the command line (and --config). Returns false when --help was printed.
bool parseNodeOptions(int argc, const char* const* argv, NodeOptions& o, std::ostream& out);

struct NodeRunResult {
  int exit_code = 0;
  std::string error;
  NodeCounters counters;
  std::uint64_t rows_written = 0;
  NodeState final_state = NodeState::kConnecting;
  DeviceLinkStats link;
  std::uint64_t cycles = 0, deadline_misses = 0;
  double jitter_p999_us = 0.0;
};

/// Runs a session until `stop` is set or the duration has passed, prints the report to `out`.
NodeRunResult runNode(const NodeOptions& o, const std::atomic<bool>& stop, std::ostream& out);

}  // namespace haptictwin::app
