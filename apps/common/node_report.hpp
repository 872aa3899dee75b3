// What haptictwin-node reports at the end of a session: the "node" object of its sidecar and
// the text it prints, from one set of numbers (docs/node.md, "Outputs").
#pragma once

#include <cstdint>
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

struct NodeReport {
  std::string device;  ///< "simulated" or "udp:HOST:PORT"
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

}  // namespace haptictwin::app
