// The real-time node's cycle (docs/node.md): device reading -> watchdog -> sensor conditioning
// -> twin step -> setpoint limits -> device command, driven through the states connecting ->
// ramping -> taring -> rendering <-> frozen -> stopping. cycle() is deterministic given its
// inputs, so tests can drive it with simulated time; runRealtime() drives it on a fixed-rate
// real-time thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include "haptictwin/errors.hpp"

#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/node/cycle_stats.hpp"
#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/node/node_record.hpp"
#include "haptictwin/node/sensor_conditioner.hpp"
#include "haptictwin/node/setpoint_limiter.hpp"
#include "haptictwin/node/spsc_ring.hpp"
#include "haptictwin/node/startup_ramp.hpp"
#include "haptictwin/node/tracking_path.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/visual/triple_buffer.hpp"
#include "haptictwin/visual/view_state.hpp"

namespace haptictwin {

struct NodeParameters {
  /// Loop rate (Hz); the twin steps by exactly 1/rate_hz every rendering cycle.
  double rate_hz = 1000.0;
  /// Busy-wait this long before each deadline instead of sleeping (s; 0: sleep only). Waking from
  /// a timer costs up to milliseconds on a virtual machine (measured in docs/node.md); spinning
  /// the last 0.2 ms costs a fifth of one core at 1 kHz.
  double spin_s = 200e-6;
  /// No fresh sensor sample for this long (s) -> the twin freezes and the setpoint is held.
  double watchdog_timeout_s = 0.02;
  /// No usable sample within this time (s) in connecting -> the run ends (hasConnectTimedOut()).
  /// Before the first rendering the run fails with nothing recorded; after it (the device was
  /// lost: a restart or reconnection that never completes) the run ends with the recording kept
  /// and a failure exit (hasLostDevice()), never a wait without end.
  double connect_timeout_s = 5.0;
  SensorConditioningParameters sensor;
  SetpointLimits limits;
  /// The robot may trail its setpoint by up to this (s): a fresh sample's actual flange pose is
  /// checked against every setpoint sent during the last max_tracking_lag_s (a TrackingPath of
  /// getTrackingPathPoses() poses, at most kMaxTrackingPathPoses), so tracking lag never counts
  /// as a pose jump. In [0, (kMaxTrackingPathPoses - 1) / rate_hz]. Default 0.05 s: the simulated
  /// robot's lag is 32.6 ms (docs/node.md, "The link"); set it to your robot's measured lag.
  double max_tracking_lag_s = 0.05;
  /// A fresh sample whose actual flange pose X_HF is farther than this from every setpoint of
  /// the recent path (m, and rad about the relative rotation's axis) is not a robot following
  /// the node: it starts over from connecting (ramp and tare), as after a device restart.
  /// 0: derived by resolved() from the other fields, the farthest the setpoint can move in one
  /// watchdog time, min(max_step * rate, max_speed) * watchdog_timeout_s (docs/node.md, "The
  /// link"): 1 m/s * 0.02 s = 0.02 m and 3 rad/s * 0.02 s = 0.06 rad with the defaults.
  double max_pose_jump_m = 0.0;
  double max_pose_jump_rad = 0.0;
  /// The UDP link only (UdpHapticDevice's NodeLinkConfig): while bound, no sample of the session
  /// accepted for this long (s), whatever else arrives, and the node starts a new handshake: a
  /// new session, then ramp and tare (a bridge that reset its sequence, or went silent).
  /// 0: derived by resolved(), kReconnectWatchdogs * watchdog_timeout_s (1 s by default).
  double reconnect_timeout_s = 0.0;
  RampParameters ramp;
  /// Throws ParameterError naming the field.
  void validate(const ParameterNamer& name = {}) const;
  /// A copy with every derived field (0: derived) computed from the others, as the node uses it.
  NodeParameters resolved() const;
  /// The poses of the recent path: rate_hz * max_tracking_lag_s (rounded up) + 1.
  std::size_t getTrackingPathPoses() const;
};

/// The derived reconnect timeout in watchdog times (NodeParameters::reconnect_timeout_s). A new
/// session costs a ramp and a tare, with the operator's hand off the handle, so a dropout that
/// rendering could resume from must never cause one: 50 watchdogs (1 s by default) is far above
/// the stalls seen on a loaded virtual machine (over 0.1 s made the loopback tests reconnect),
/// and still recovers a bridge that lost its sequence within a second.
inline constexpr double kReconnectWatchdogs = 50.0;

/// What the node counts (all since construction).
struct NodeCounters {
  std::uint64_t cycles = 0;
  std::uint64_t rendering_cycles = 0;  ///< twin steps
  std::uint64_t frozen_cycles = 0, ramp_cycles = 0, tare_cycles = 0, connect_cycles = 0;
  std::uint64_t freezes = 0;           ///< transitions into kFrozen
  std::uint64_t startup_restarts = 0;  ///< ramps or tares abandoned: stale data or a device fault
  /// Back to connecting from any state because the device's session changed (a restart).
  std::uint64_t device_restarts = 0;
  /// Back to connecting because the actual pose left the recent path by more than max_pose_jump_*.
  std::uint64_t pose_jumps = 0;
  std::uint64_t watchdog_trips = 0;   ///< freezes because the data went stale
  std::uint64_t sensor_expired = 0;   ///< freezes because readings stayed invalid
  std::uint64_t device_stops = 0;     ///< freezes because the device reported a stop or fault
  std::uint64_t engine_failures = 0;  ///< freezes because the twin's engine failed a step
  std::uint64_t records_dropped = 0;  ///< the writer could not keep up (ring full)
};

class HapticNode {
 public:
  /// Does not own its parts. `ring` may be null (nothing recorded). Throws ParameterError.
  HapticNode(Twin& twin, HapticDevice& device, const NodeParameters& params,
             SpscRing<NodeRecord>* ring);

  /// One cycle at now_ns (CLOCK_MONOTONIC or simulated). Never allocates or throws, freezes
  /// included (Twin::stopMotion).
  void cycle(std::int64_t now_ns) noexcept;

  /// Every cycle also writes the twin's state into `views` (null: none), for the viewer thread.
  void setViewOutput(TripleBuffer<ViewState>* views) { views_ = views; }
  /// The twin touches `contact` (its engine's ContactModel): the summary takes the contact
  /// figures of every step (SessionSummary::setContact). Before the loop: allocates.
  void setContact(const ContactModel& contact) { summary_.setContact(contact); }

  /// The wall-clock time spent rendering (s), for the session summary's steps/s figure.
  void setWallTime(double seconds) { summary_.setWallTime(seconds); }

  /// From the next cycle on: hold the setpoint, report kStopping, step no more.
  void requestStop() noexcept { stop_requested_ = true; }

  NodeState getState() const { return state_; }
  const NodeCounters& getCounters() const { return counters_; }
  const SensorConditioner& getConditioner() const { return conditioner_; }
  const SetpointLimiter& getLimiter() const { return limiter_; }
  const StartupRamp& getRamp() const { return ramp_; }
  const SessionSummary& getSummary() const { return summary_; }
  const DeviceReading& getLastReading() const { return reading_; }
  const DeviceCommand& getLastCommand() const { return command_; }
  const Twin& getTwin() const { return twin_; }
  const NodeParameters& getParameters() const { return params_; }
  /// Time (s) since the first cycle; the first time rendering started (-1: never).
  double getElapsed_s() const { return elapsed_s_; }
  double getRenderingStart_s() const { return rendering_start_s_; }
  /// The connect timeout passed without a sample.
  bool hasConnectTimedOut() const { return connect_timed_out_; }
  /// The connect timeout passed after rendering had started: the device was lost mid-session.
  bool hasLostDevice() const { return connect_timed_out_ && rendering_start_s_ >= 0.0; }

 private:
  void enter(NodeState s) noexcept;
  /// True (and counted) when the device restarted or its pose left the recent path: the node
  /// must start over.
  bool deviceRestarted() noexcept;
  /// Back to connecting; the twin is stopped where it is, and the next ramp starts from the robot.
  void startOver() noexcept;
  void record(std::int64_t now_ns, const Vector6d& raw) noexcept;
  void fillCommand() noexcept;

  Twin& twin_;
  HapticDevice& device_;
  NodeParameters params_;
  SpscRing<NodeRecord>* ring_;
  double dt_;
  SensorConditioner conditioner_;
  SetpointLimiter limiter_;
  TrackingPath path_;  // the setpoints sent in the last max_tracking_lag_s
  StartupRamp ramp_;
  SessionSummary summary_;
  DeviceReading reading_;
  DeviceCommand command_;
  NodeCounters counters_;
  NodeState state_ = NodeState::kConnecting;
  std::int64_t start_ns_ = -1, last_fresh_ns_ = -1;
  std::uint64_t cycles_since_sample_ = 0;
  std::uint64_t session_id_ = 0;  // the device session the current ramp, tare or rendering uses
  double elapsed_s_ = 0.0, rendering_start_s_ = -1.0, connecting_since_s_ = 0.0;
  bool stop_requested_ = false, connect_timed_out_ = false;
  Vector6d wrench_F_H_ = Vector6d::Zero();  // conditioned, at F in H [N; N m]
  NodeRecord rec_;
  TripleBuffer<ViewState>* views_ = nullptr;
  ViewState view_;
};

/// Runs `node` on the calling thread at its rate with absolute deadlines until `stop` is set,
/// the twin has stepped `duration_s` of its time (duration_s * rate steps; <= 0: no limit), or the
/// connect timeout passes; then runs five kStopping cycles. Fills `stats`. The caller decides about
/// enableRealtime(). Throws std::invalid_argument (countRealtimeSteps) before the first cycle;
/// the cycles themselves do not throw.
void runRealtime(HapticNode& node, const std::atomic<bool>& stop, double duration_s,
                 CycleStats& stats);

/// The cycles of runRealtime() alone, for `steps` twin steps (countRealtimeSteps; 0: no limit):
/// nothing in it allocates per cycle (its allocations are the loop's: a caller counts them).
/// Throws std::invalid_argument for a bad spin time (PeriodicClock) before the first cycle.
void runRealtimeCycles(HapticNode& node, const std::atomic<bool>& stop, std::uint64_t steps,
                       CycleStats& stats);

/// The twin steps of a run of `duration_s` (s) at `rate_hz` (Hz): 0 (until stopped) for a finite
/// duration <= 0, else countSteps with dt = 1 / rate_hz, at most kMaxRealtimeSteps. Throws
/// std::invalid_argument naming the value for a non-finite or too long duration, or a rate whose
/// period is not finite or below kMinControlPeriod_s (NaN, infinite, <= 0 or above 1 MHz).
std::uint64_t countRealtimeSteps(double duration_s, double rate_hz);

}  // namespace haptictwin
