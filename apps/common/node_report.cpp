#include "node_report.hpp"

#include <cstdlib>

#include "haptictwin/node/link_report.hpp"
#include "haptictwin/node/udp_haptic_device.hpp"

namespace haptictwin::app {

namespace {

// The link and rejected lines (without the last newline) of a DDS participant: no sessions,
// hellos or datagrams.
void printRos2Link(std::ostream& out, const Ros2Report& ros2, const DeviceLinkStats& l) {
  out << "ROS 2 domain " << ros2.domain_id << " (CYCLONEDDS_URI "
      << (ros2.cyclonedds_uri ? *ros2.cyclonedds_uri : std::string("unset")) << "): " << l.received
      << " wrench samples, " << l.poses_received << " poses received, " << l.sent
      << " targets sent (" << l.send_errors << " not sent), " << l.viewer_published
      << " viewer messages published\n  rejected: " << l.rejected << " (" << l.wrong_frame
      << " wrong frame_id, " << l.missing_joints << " missing joints, " << l.non_finite
      << " not finite, " << l.multiple_publishers << " while several wrench publishers matched)";
}

// The link and rejected lines of the UDP link (and the simulated device's, all zero).
void printUdpLink(std::ostream& out, const DeviceLinkStats& l, const RoundTripReport* round_trip) {
  out << l.received << " samples, " << l.lost << " lost, " << l.sent << " setpoints sent";
  if (round_trip) {
    out << "; round trip p50 " << round_trip->p50_us << " us, p99 " << round_trip->p99_us << " us";
  }
  out << "; " << l.sessions_started << " sessions, " << l.hellos << " hellos ("
      << l.hello_send_errors << " not sent), " << l.reconnects << " reconnects\n  rejected: ";
  printRejects(out, l.rejects);
  out << "; refusals from the device: ";
  printRefusals(out, l.refusals);
  out << "; " << l.drain_limited << " cycles at the drain bound (" << l.drain_bound
      << " datagrams, receive buffer " << l.receive_buffer_bytes << " bytes), " << l.kernel_drops
      << " kernel drops";
}

}  // namespace

std::string describeStartFailures(const NodeCounters& c) {
  std::string counts, hints;
  auto add = [&](std::uint64_t n, const char* what, const char* hint) {
    if (n == 0) return;
    counts += (counts.empty() ? " after " : ", ") + std::to_string(n) + " " + what;
    if (*hint != '\0') hints += std::string(hints.empty() ? " (" : "; ") + hint;
  };
  add(c.pose_jumps, "pose jumps",
      "pose jumps: the haptic robot does not follow the flange targets; check that its "
      "controller is active and takes them, and that the twin's start pose is within its reach");
  add(c.startup_restarts, "start-up restarts",
      "start-up restarts: the samples went stale or the device reported a fault during the ramp "
      "or the tare");
  add(c.device_restarts, "device restarts", "");
  return hints.empty() ? counts : counts + hints + ")";
}

Ros2Report makeRos2Report(int domain_id) {
  Ros2Report r;
  r.domain_id = domain_id;
  if (const char* uri = std::getenv("CYCLONEDDS_URI")) r.cyclonedds_uri = uri;
  return r;
}

NodeReport makeNodeReport(const HapticNode& node, const HapticDevice& device,
                          const CycleStats& stats, const RealtimeStatus& realtime,
                          std::uint64_t rows_written) {
  NodeReport r;
  r.device = device.getName();
  r.used = node.getParameters();
  r.device_lost = node.hasLostDevice();
  r.realtime = realtime;
  r.counters = node.getCounters();
  r.rows_written = rows_written;
  const SensorConditioner& sc = node.getConditioner();
  r.bias_F_H = sc.getBias();
  r.sensor_not_finite = sc.getNumRejectedNotFinite();
  r.sensor_absurd = sc.getNumRejectedAbsurd();
  r.sensor_saturated = sc.getNumSaturated();
  r.tare_restarts = sc.getNumTareRestarts();
  const SetpointLimiter& lim = node.getLimiter();
  r.step_limited = lim.getNumStepLimited();
  r.speed_limited = lim.getNumSpeedLimited();
  r.setpoints_rejected = lim.getNumRejected();
  r.link = device.getLinkStats();
  if (const auto* udp = dynamic_cast<const UdpHapticDevice*>(&device)) {
    const DurationHistogram& rtt = udp->getRoundTrip();
    r.has_round_trip = true;
    r.round_trip = {rtt.getCount(), static_cast<double>(rtt.calcPercentile_ns(0.5)) * 1e-3,
                    static_cast<double>(rtt.calcPercentile_ns(0.99)) * 1e-3,
                    static_cast<double>(rtt.getMax_ns()) * 1e-3};
  }
  r.timing = stats;
  return r;
}

Json NodeReport::toJson() const {
  const NodeCounters& c = counters;
  const DeviceLinkStats& l = link;
  Json j = {{"device", device},
            {"rate_hz", used.rate_hz},
            {"sensor_reports", toString(used.sensor.reports)},
            {"max_tracking_lag_s", used.max_tracking_lag_s},
            {"max_pose_jump_m", used.max_pose_jump_m},
            {"max_pose_jump_rad", used.max_pose_jump_rad},
            {"reconnect_timeout_s", used.reconnect_timeout_s},
            {"device_lost", device_lost},
            {"sched_fifo", realtime.fifo},
            {"mlockall", realtime.locked},
            {"cycles", c.cycles},
            {"rendering_cycles", c.rendering_cycles},
            {"rows_written", rows_written},
            {"records_dropped", c.records_dropped},
            {"connect_cycles", c.connect_cycles},
            {"ramp_cycles", c.ramp_cycles},
            {"tare_cycles", c.tare_cycles},
            {"frozen_cycles", c.frozen_cycles},
            {"freezes", c.freezes},
            {"startup_restarts", c.startup_restarts},
            {"device_restarts", c.device_restarts},
            {"pose_jumps", c.pose_jumps},
            {"watchdog_trips", c.watchdog_trips},
            {"sensor_expired", c.sensor_expired},
            {"device_stops", c.device_stops},
            {"engine_failures", c.engine_failures},
            // A freeze or a restart stopped the twin; a wrench log cannot express that.
            {"replay_exact", c.freezes + c.device_restarts + c.pose_jumps == 0},
            {"bias", std::vector<double>(bias_F_H.data(), bias_F_H.data() + 6)},
            {"sensor",
             {{"not_finite", sensor_not_finite},
              {"absurd", sensor_absurd},
              {"saturated", sensor_saturated},
              {"tare_restarts", tare_restarts}}},
            {"setpoint_limits",
             {{"step_limited", step_limited},
              {"speed_limited", speed_limited},
              {"rejected", setpoints_rejected}}}};
  // The flat numbers first (tools read them as a flat object), then the reasons. The keys of
  // one device only (UDP's sessions, hellos, datagrams; DDS's poses and frame_id checks) are in
  // its report only: a zero there would read as measured. rejected_total is every sample
  // rejected, whatever the device counts it by.
  Json link_json = {{"received", l.received},
                    {"rejected", l.rejected},
                    {"sent", l.sent},
                    {"send_errors", l.send_errors},
                    {"rejected_total", ros2 ? l.rejected : l.rejects.total()}};
  if (ros2) {
    link_json["poses_received"] = l.poses_received;
    link_json["wrong_frame"] = l.wrong_frame;
    link_json["missing_joints"] = l.missing_joints;
    link_json["non_finite"] = l.non_finite;
    link_json["multiple_publishers"] = l.multiple_publishers;
    link_json["viewer_published"] = l.viewer_published;
  } else {
    link_json.update(Json{{"duplicates", l.duplicates},
                          {"stale", l.stale},
                          {"lost", l.lost},
                          {"foreign", l.foreign},
                          {"sessions_started", l.sessions_started},
                          {"sessions_ended", l.sessions_ended},
                          {"hellos", l.hellos},
                          {"hello_send_errors", l.hello_send_errors},
                          {"reconnects", l.reconnects},
                          {"drain_limited", l.drain_limited},
                          {"kernel_drops", l.kernel_drops},
                          {"receive_buffer_bytes", l.receive_buffer_bytes},
                          {"drain_bound", l.drain_bound},
                          {"rejected_by_reason", malformedJson(l.rejects)},
                          {"rejects", rejectsJson(l.rejects)},
                          {"refusals", refusalsJson(l.refusals)}});
  }
  if (has_round_trip) {
    link_json["round_trip"] = {{"count", round_trip.count},
                               {"p50_us", round_trip.p50_us},
                               {"p99_us", round_trip.p99_us},
                               {"max_us", round_trip.max_us}};
  }
  j["link"] = std::move(link_json);
  if (ros2) {
    j["ros2"] = {{"domain_id", ros2->domain_id},
                 {"cyclonedds_uri", ros2->cyclonedds_uri ? Json(*ros2->cyclonedds_uri) : Json()}};
  }
  j["timing"] = timing.toJson();
  return j;
}

void NodeReport::printText(std::ostream& out) const {
  const NodeCounters& c = counters;
  const DeviceLinkStats& l = link;
  out << "haptictwin-node: " << device << ", " << c.rendering_cycles << " twin steps recorded to "
      << output << " (" << rows_written << " rows + the initial one), " << wrench_log << ", "
      << sidecar << "\n"
      << "  states: " << c.connect_cycles << " connecting, " << c.ramp_cycles << " ramping, "
      << c.tare_cycles << " taring, " << c.rendering_cycles << " rendering, " << c.frozen_cycles
      << " frozen cycles; " << c.freezes << " freezes (" << c.watchdog_trips << " watchdog, "
      << c.sensor_expired << " sensor, " << c.device_stops << " device, " << c.engine_failures
      << " engine); " << c.startup_restarts << " start-up restarts, " << c.device_restarts
      << " device restarts, " << c.pose_jumps << " pose jumps\n"
      << "  sensor: bias [" << bias_F_H.transpose() << "], " << sensor_not_finite << " not finite, "
      << sensor_absurd << " absurd, " << sensor_saturated << " saturated; setpoint limits acted "
      << step_limited << " (step) + " << speed_limited << " (speed) times\n"
      << "  link: ";
  if (ros2) {
    printRos2Link(out, *ros2, l);
  } else {
    printUdpLink(out, l, has_round_trip ? &round_trip : nullptr);
  }
  out << "\n  timing: ";
  timing.printText(out);
  out << "  real-time: SCHED_FIFO " << (realtime.fifo ? "yes" : "no") << ", mlockall "
      << (realtime.locked ? "yes" : "no") << "\n";
}

}  // namespace haptictwin::app
