// What haptictwin-node reports at the end of a session: the "node" object of its sidecar and
// the text it prints, from one set of numbers (docs/node.md, "Outputs").
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "haptictwin/io/json.hpp"
#include "haptictwin/node/cycle_stats.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/haptic_node.hpp"
#include "haptictwin/node/periodic_clock.hpp"

namespace haptictwin::app {

/// The round trip setpoint -> sample of the UDP link (us).
struct RoundTripReport {
  std::uint64_t count = 0;
  double p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
};

/// How the ROS 2 device joined the ROS 2 graph (docs/ros2.md, "Domain and CYCLONEDDS_URI").
struct Ros2Report {
  int domain_id = 0;  ///< the DDS domain actually used (--ros2-domain, else ROS_DOMAIN_ID, else 0)
  /// CYCLONEDDS_URI as given in the environment (Cyclone DDS reads it); none when unset.
  std::optional<std::string> cyclonedds_uri;
};

/// The report of a participant on `domain_id`, the domain the device resolved and created it on
/// (Ros2HapticDevice::getDomainId(): not resolved again here), and CYCLONEDDS_URI from the
/// environment now.
Ros2Report makeRos2Report(int domain_id);

struct NodeReport {
  std::string device;  ///< "simulated", "udp:HOST:PORT" or "ros2:<domain>"
  /// The files of the session: trajectory CSV, wrench log, sidecar.
  std::string output, wrench_log, sidecar;
  /// The node's parameters as it used them (derived bounds resolved).
  NodeParameters used;
  bool device_lost = false;
  RealtimeStatus realtime;
  NodeCounters counters;
  std::uint64_t rows_written = 0;        ///< trajectory rows after the initial one
  Vector6d bias_F_H = Vector6d::Zero();  ///< the tared sensor bias, at F in H (N; N m)
  std::uint64_t sensor_not_finite = 0, sensor_absurd = 0, sensor_saturated = 0;
  std::uint64_t tare_restarts = 0;
  std::uint64_t step_limited = 0, speed_limited = 0, setpoints_rejected = 0;
  DeviceLinkStats link;
  bool has_round_trip = false;  ///< the UDP link only
  RoundTripReport round_trip;
  /// The ROS 2 device only: its domain and CYCLONEDDS_URI, and with it the ROS 2 counters of
  /// `link` (poses_received ... viewer_published) in the JSON and the text.
  std::optional<Ros2Report> ros2;
  CycleStats timing{1};  ///< the loop's (makeNodeReport copies it; 1 ns: a placeholder period)

  /// The sidecar's "node" object (keys in docs/node.md). Not real-time: allocates.
  Json toJson() const;
  /// The summary haptictwin-node prints: the files, states, sensor, link, rejects, timing and
  /// real-time lines (the caller adds the felt-mass line).
  void printText(std::ostream& out) const;
};

/// The report of `node` on `device` after its loop ended, timed by `stats`, with `realtime` as
/// enableRealtime() returned it and `rows_written` trajectory rows published. Call after the
/// loop thread joined (reads the node's and device's counters).
NodeReport makeNodeReport(const HapticNode& node, const HapticDevice& device,
                          const CycleStats& stats, const RealtimeStatus& realtime,
                          std::uint64_t rows_written);

/// What kept the node from starting although samples came, for the connect-timeout message: ""
/// when none of these counters is non-zero, else " after 12 pose jumps, 3 start-up restarts"
/// with the fix where one is clear ("pose jumps: the haptic robot does not follow ...").
std::string describeStartFailures(const NodeCounters& c);

}  // namespace haptictwin::app
