#include "option_tables_node.hpp"
#include "option_tables_session.hpp"

#include "app_options.hpp"

namespace haptictwin::app {

namespace {

using N = NodeParameters;

OptionTable<N> sensorPart() {
  using C = SensorConditioningParameters;
  OptionTable<C> t = {
      numberEntry<C>("tare", HT_MEMBER(C, tare_duration_s), "s",
                     "bias estimation window at the initial pose; 0: no tare"),
      numberEntry<C>("tare-max-spread-force", HT_MEMBER(C, tare_max_spread_N), "N",
                     "tare restarts if a force component varies more than this"),
      numberEntry<C>("tare-max-spread-moment", HT_MEMBER(C, tare_max_spread_Nm), "N m",
                     "tare restarts if a moment component varies more than this"),
      numberEntry<C>("cutoff", HT_MEMBER(C, cutoff_hz), "Hz",
                     "first-order low-pass cutoff, below half the loop rate; 0: off"),
      numberEntry<C>("deadband-force", HT_MEMBER(C, deadband_N), "N", "force deadband"),
      numberEntry<C>("deadband-moment", HT_MEMBER(C, deadband_Nm), "N m", "moment deadband"),
      numberEntry<C>("saturate-force", HT_MEMBER(C, max_force_N), "N", "force saturation"),
      numberEntry<C>("saturate-moment", HT_MEMBER(C, max_moment_Nm), "N m", "moment saturation"),
      numberEntry<C>("reject-force", HT_MEMBER(C, reject_force_N), "N",
                     "a reading beyond this force is absurd: rejected"),
      numberEntry<C>("reject-moment", HT_MEMBER(C, reject_moment_Nm), "N m",
                     "a reading beyond this moment is absurd: rejected"),
      numberEntry<C>("max-hold", HT_MEMBER(C, max_hold_s), "s",
                     "after rejected readings, the last good one is held at most this long"),
      sensorReportsEntry<C>(HT_MEMBER(C, reports)),
  };
  return project(t, &N::sensor);
}

OptionTable<N> safetyPart() {
  using L = SetpointLimits;
  using R = RampParameters;
  const OptionTable<N> watch = {
      numberEntry<N>("watchdog", HT_MEMBER(N, watchdog_timeout_s), "s",
                     "no fresh sensor data for this long: the twin freezes"),
      numberEntry<N>("connect-timeout", HT_MEMBER(N, connect_timeout_s), "s",
                     "no usable sample within this time while connecting, at start or after "
                     "losing the device: the run ends (a session that rendered keeps its "
                     "recording and fails)"),
  };
  const OptionTable<L> limits = {
      numberEntry<L>("max-step", HT_MEMBER(L, max_step_m), "m", "setpoint step limit per cycle"),
      numberEntry<L>("max-step-rot", HT_MEMBER(L, max_step_rad), "rad", "rotation step limit"),
      numberEntry<L>("max-speed", HT_MEMBER(L, max_speed_mps), "m/s", "setpoint speed limit"),
      numberEntry<L>("max-speed-rot", HT_MEMBER(L, max_speed_radps), "rad/s",
                     "setpoint angular speed limit"),
  };
  const OptionTable<R> ramp = {
      numberEntry<R>("ramp-speed", HT_MEMBER(R, speed_mps), "m/s", "start-up ramp: peak speed"),
      numberEntry<R>("ramp-speed-rot", HT_MEMBER(R, speed_radps), "rad/s",
                     "start-up ramp: peak angular speed"),
      numberEntry<R>("ramp-tolerance", HT_MEMBER(R, tolerance_m), "m",
                     "rendering starts when the robot is this close to the twin's pose"),
      numberEntry<R>("ramp-tolerance-rot", HT_MEMBER(R, tolerance_rad), "rad",
                     "... and this close"),
  };
  const OptionTable<N> path = {
      numberEntry<N>("max-tracking-lag", HT_MEMBER(N, max_tracking_lag_s), "s",
                     "the robot may trail its setpoint by this much: its pose is checked against "
                     "every setpoint sent in this time"),
      numberEntry<N>("max-pose-jump", HT_MEMBER(N, max_pose_jump_m), "m",
                     "the robot farther than this from each setpoint of that recent path: start "
                     "over with a ramp and tare; 0: min(max-step * rate, max-speed) * watchdog"),
      numberEntry<N>("max-pose-jump-rot", HT_MEMBER(N, max_pose_jump_rad), "rad",
                     "... or turned farther than this; 0: min(max-step-rot * rate, "
                     "max-speed-rot) * watchdog"),
      numberEntry<N>(
          "reconnect-timeout", HT_MEMBER(N, reconnect_timeout_s), "s",
          ("UDP: no sample taken for this long, a new handshake, ramp and tare; ROS 2: no "
           "wrench for this long ends the session (device lost); 0: " +
           shortestText(kReconnectWatchdogs) + " * watchdog")
              .c_str()),
  };
  return concat(concat(concat(watch, project(limits, &N::limits)), project(ramp, &N::ramp)), path);
}

}  // namespace

const OptionTable<N>& nodeLoopTable() {
  static const OptionTable<N> table = {
      rateEntry<N>(HT_MEMBER(N, rate_hz), "the twin steps 1/rate s per cycle"),
      numberEntry<N>("spin", HT_MEMBER(N, spin_s), "s",
                     "busy-wait this long before each deadline instead of sleeping; 0: sleep only"),
  };
  return table;
}

const OptionTable<N>& nodeSensorTable() {
  static const OptionTable<N> table = sensorPart();
  return table;
}

const OptionTable<N>& nodeSafetyTable() {
  static const OptionTable<N> table = safetyPart();
  return table;
}

const OptionTable<N>& nodeParameterTable() {
  static const OptionTable<N> table =
      concat(concat(nodeLoopTable(), nodeSensorTable()), nodeSafetyTable());
  return table;
}

}  // namespace haptictwin::app
