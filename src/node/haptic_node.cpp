#include "haptictwin/node/haptic_node.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/util/step_count.hpp"

namespace haptictwin {

const char* toString(NodeState state) {
  switch (state) {
    case NodeState::kConnecting:
      return "connecting";
    case NodeState::kRamping:
      return "ramping";
    case NodeState::kRendering:
      return "rendering";
    case NodeState::kFrozen:
      return "frozen";
    case NodeState::kStopping:
      return "stopping";
    case NodeState::kTaring:
      return "taring";
  }
  return "unknown";
}

void NodeParameters::validate(const ParameterNamer& name) const {
  const std::string what = name ? "" : "node parameter ";
  auto show = [&](const char* field, double v, const char* unit) {
    return describeParameter(name, field, v, unit);
  };
  auto positive = [&](const char* field, double v, const char* unit) {
    requirePositiveParameter(name, "node parameter", field, v, unit);
  };
  positive("rate_hz", rate_hz, "Hz");
  positive("watchdog_timeout_s", watchdog_timeout_s, "s");
  positive("connect_timeout_s", connect_timeout_s, "s");
  const std::string cycle = shortestText(1.0 / rate_hz) + " s at " + show("rate_hz", rate_hz, "Hz");
  if (watchdog_timeout_s < 1.0 / rate_hz) {
    throw ParameterError(what + show("watchdog_timeout_s", watchdog_timeout_s, "s") +
                         " is shorter than one cycle (" + cycle + ")");
  }
  if (!(spin_s >= 0.0) || spin_s >= 1.0 / rate_hz) {
    throw ParameterError(what + show("spin_s", spin_s, "s") +
                         " must be in [0, one cycle = " + cycle + ")");
  }
  sensor.validate(name);
  // The filter runs once per cycle: a cutoff at or above the loop's Nyquist frequency does not
  // low-pass anything the loop can see (alpha ~ 1), so it is a mistake, not a setting.
  if (sensor.cutoff_hz >= 0.5 * rate_hz) {
    throw ParameterError(what + show("cutoff_hz", sensor.cutoff_hz, "Hz") +
                         " must be below half the loop rate (" + shortestText(0.5 * rate_hz) +
                         " Hz at " + show("rate_hz", rate_hz, "Hz") + "): give " +
                         (name ? name("cutoff_hz") : std::string("cutoff_hz")) + " below " +
                         shortestText(0.5 * rate_hz) + " Hz, or 0 to turn the low-pass off");
  }
  limits.validate(name);
  ramp.validate(name);
  if (!(max_tracking_lag_s >= 0.0) || !std::isfinite(max_tracking_lag_s) ||
      max_tracking_lag_s * rate_hz + 1.0 > static_cast<double>(kMaxTrackingPathPoses)) {
    const std::string bound =
        shortestText(static_cast<double>(kMaxTrackingPathPoses - 1) / rate_hz);
    throw ParameterError(what + show("max_tracking_lag_s", max_tracking_lag_s, "s") +
                         " must be in [0, " + bound + "] s at " + show("rate_hz", rate_hz, "Hz") +
                         " (at most " + std::to_string(kMaxTrackingPathPoses) +
                         " setpoints are kept)");
  }
  // 0 (derived) or a bound of its own; a robot one cycle behind its setpoint is normal tracking,
  // never a jump.
  auto derivedOrAtLeastOneStep = [&](const char* field, double v, double step, double speed,
                                     const char* unit) {
    if (v == 0.0) return;
    positive(field, v, unit);
    const double one_cycle = std::min(step, speed / rate_hz);
    if (v < one_cycle) {
      throw ParameterError(what + show(field, v, unit) + " is below one cycle's setpoint step (" +
                           shortestText(one_cycle) + " " + unit +
                           "): normal tracking would count as a pose jump");
    }
  };
  derivedOrAtLeastOneStep("max_pose_jump_m", max_pose_jump_m, limits.max_step_m,
                          limits.max_speed_mps, "m");
  derivedOrAtLeastOneStep("max_pose_jump_rad", max_pose_jump_rad, limits.max_step_rad,
                          limits.max_speed_radps, "rad");
  if (reconnect_timeout_s != 0.0) {
    positive("reconnect_timeout_s", reconnect_timeout_s, "s");
    if (reconnect_timeout_s < watchdog_timeout_s) {
      throw ParameterError(what + show("reconnect_timeout_s", reconnect_timeout_s, "s") +
                           " is shorter than " +
                           show("watchdog_timeout_s", watchdog_timeout_s, "s") +
                           ": the watchdog freezes first, a reconnection only after it");
    }
  }
}

NodeParameters NodeParameters::resolved() const {
  NodeParameters p = *this;
  // The farthest the setpoint itself moves in one watchdog time (docs/node.md, "The link").
  if (p.max_pose_jump_m == 0.0) {
    p.max_pose_jump_m =
        std::min(limits.max_step_m * rate_hz, limits.max_speed_mps) * watchdog_timeout_s;
  }
  if (p.max_pose_jump_rad == 0.0) {
    p.max_pose_jump_rad =
        std::min(limits.max_step_rad * rate_hz, limits.max_speed_radps) * watchdog_timeout_s;
  }
  if (p.reconnect_timeout_s == 0.0)
    p.reconnect_timeout_s = kReconnectWatchdogs * watchdog_timeout_s;
  return p;
}

std::size_t NodeParameters::getTrackingPathPoses() const {
  // Rounded up (less a rounding error: 0.05 s * 1000 Hz is 50 cycles, not 51).
  return static_cast<std::size_t>(std::ceil(max_tracking_lag_s * rate_hz - 1e-9)) + 1;
}

namespace {

NodeParameters validated(const NodeParameters& p) {
  p.validate();
  return p.resolved();
}

}  // namespace

HapticNode::HapticNode(Twin& twin, HapticDevice& device, const NodeParameters& params,
                       SpscRing<NodeRecord>* ring)
    : twin_(twin),
      device_(device),
      params_(validated(params)),
      ring_(ring),
      dt_(1.0 / params.rate_hz),
      conditioner_(params.sensor),
      limiter_(params.limits, twin.getX_HF_setpoint()),
      path_(params_.getTrackingPathPoses()),
      ramp_(params.ramp),
      summary_(twin) {
  if (twin.getModel().getNumJoints() > DeviceCommand::kMaxJoints) {
    throw ParameterError("the node handles at most " + std::to_string(DeviceCommand::kMaxJoints) +
                         " joints; the model '" + twin.getModel().getRobotName() + "' has " +
                         std::to_string(twin.getModel().getNumJoints()));
  }
  fillCommand();
}

void HapticNode::enter(NodeState s) noexcept {
  if (s == NodeState::kFrozen && state_ != NodeState::kFrozen) ++counters_.freezes;
  if (s == NodeState::kRendering && rendering_start_s_ < 0.0) rendering_start_s_ = elapsed_s_;
  state_ = s;
}

bool HapticNode::deviceRestarted() noexcept {
  // Connecting takes whatever session comes; stopping only holds the setpoint.
  if (state_ == NodeState::kConnecting || state_ == NodeState::kStopping || !reading_.valid) {
    return false;
  }
  if (reading_.session_id != session_id_) {
    ++counters_.device_restarts;
    return true;
  }
  if (!reading_.fresh) return false;
  // A non-finite pose is not a jump: the conditioner and limiter handle it.
  if (!reading_.X_HF.matrix().allFinite()) return false;
  // Against every setpoint sent in the last max_tracking_lag_s: a robot trailing its setpoint is
  // on its path; one that left it is not following this node.
  if (!path_.isNear(reading_.X_HF, params_.max_pose_jump_m, params_.max_pose_jump_rad)) {
    ++counters_.pose_jumps;
    return true;
  }
  return false;
}

void HapticNode::startOver() noexcept {
  // The twin stops where it is (a freeze's stop, not a reset): the new ramp brings the robot
  // from wherever it now is to the twin's flange pose, and the tare runs again there.
  if (state_ == NodeState::kRendering || state_ == NodeState::kFrozen) twin_.stopMotion();
  enter(NodeState::kConnecting);
  connecting_since_s_ = elapsed_s_;
}

void HapticNode::cycle(std::int64_t now_ns) noexcept {
  if (start_ns_ < 0) start_ns_ = now_ns;
  elapsed_s_ = static_cast<double>(now_ns - start_ns_) * 1e-9;
  ++counters_.cycles;
  ++cycles_since_sample_;

  device_.poll(now_ns, reading_);
  // The one place a reaction sensor's reading is negated (wrench_sign.hpp); poll() writes the
  // wrench only with a fresh sample.
  if (reading_.fresh) convertToApplied(params_.sensor.reports, reading_.wrench_F_H);
  double sample_dt = 0.0;
  if (reading_.fresh) {
    last_fresh_ns_ = now_ns;
    sample_dt = static_cast<double>(cycles_since_sample_) * dt_;
    cycles_since_sample_ = 0;
  }
  const bool stale = last_fresh_ns_ < 0 || static_cast<double>(now_ns - last_fresh_ns_) * 1e-9 >
                                               params_.watchdog_timeout_s;
  const bool device_ok = reading_.valid && (reading_.flags & kDeviceReady) &&
                         !(reading_.flags & (kProtectiveStop | kSensorFault));
  if (stop_requested_) enter(NodeState::kStopping);
  // A restart's cycle is a connecting one: the device holds still, the next sample starts the ramp.
  const bool restarted = deviceRestarted();
  if (restarted) startOver();

  switch (state_) {
    case NodeState::kConnecting:
      ++counters_.connect_cycles;
      if (reading_.fresh && device_ok && !restarted) {
        // Start from where the robot is, never from where we think it should be.
        limiter_.reset(reading_.X_HF);
        path_.reset(reading_.X_HF);  // the old path is not this ramp's
        ramp_.start(reading_.X_HF, twin_.getX_HF_setpoint());
        session_id_ = reading_.session_id;
        enter(NodeState::kRamping);
      } else if (elapsed_s_ - connecting_since_s_ > params_.connect_timeout_s) {
        // Bounded in every connecting period: a device that never comes back ends the run (a
        // session that has rendered keeps its recording, hasLostDevice()).
        connect_timed_out_ = true;
      }
      break;
    case NodeState::kRamping:
    case NodeState::kTaring:
      if (stale || !device_ok) {
        // Start-up needs a live, healthy device: a dropout or a fault sends the node back to
        // connecting, and the next ramp starts from wherever the robot then is. A tare never
        // takes in readings the device flags as faulty.
        ++counters_.startup_restarts;
        startOver();
        break;
      }
      if (state_ == NodeState::kRamping) {
        ++counters_.ramp_cycles;
        limiter_.limit(dt_, ramp_.update(dt_));
        if (ramp_.hasArrived(reading_.X_HF)) {
          conditioner_.startTare();
          enter(NodeState::kTaring);
        }
      } else {
        ++counters_.tare_cycles;
        if (reading_.fresh) {
          conditioner_.update(sample_dt, reading_.wrench_F_H);
          if (conditioner_.getStatus() == SensorStatus::kOk) enter(NodeState::kRendering);
        }
      }
      break;
    case NodeState::kRendering:
    case NodeState::kFrozen: {
      if (reading_.fresh) conditioner_.update(sample_dt, reading_.wrench_F_H);
      const bool expired = conditioner_.getStatus() == SensorStatus::kExpired;
      if (state_ == NodeState::kRendering && (stale || !device_ok || expired)) {
        if (stale) {
          ++counters_.watchdog_trips;
        } else if (!device_ok) {
          ++counters_.device_stops;
        } else {
          ++counters_.sensor_expired;
        }
        enter(NodeState::kFrozen);
        twin_.stopMotion();
      } else if (state_ == NodeState::kFrozen && reading_.fresh && device_ok &&
                 conditioner_.getStatus() == SensorStatus::kOk) {
        enter(NodeState::kRendering);  // only fresh, good data resumes rendering
      }
      if (state_ == NodeState::kRendering) {
        wrench_F_H_ = conditioner_.getOutput();
        twin_.step(dt_, wrench_F_H_);
        summary_.add(twin_);
        limiter_.limit(dt_, twin_.getX_HF_setpoint());
        ++counters_.rendering_cycles;
        record(now_ns, reading_.wrench_F_H);
        if (twin_.getLastStepStatus() == StepStatus::kEngineFailed) {
          // The engine held its state; stop it there, as the watchdog does, until fresh good
          // data resumes rendering from rest.
          ++counters_.engine_failures;
          enter(NodeState::kFrozen);
          twin_.stopMotion();
        }
      } else {
        ++counters_.frozen_cycles;  // the setpoint stays the limiter's last output
      }
      break;
    }
    case NodeState::kStopping:
      break;
  }
  fillCommand();
  path_.push(command_.X_HF_setpoint);
  device_.send(now_ns, command_);
  if (views_) {
    fillViewState(twin_, toString(state_), view_);
    views_->write(view_);
  }
}

void HapticNode::fillCommand() noexcept {
  command_.state = state_;
  command_.X_HF_setpoint = limiter_.getOutput();
  const int n = twin_.getModel().getNumJoints();
  command_.num_joints = n;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    command_.q[k] = twin_.getQ()[i];
    command_.qd[k] = twin_.getQd()[i];
    command_.limit[k] = static_cast<std::int8_t>(twin_.getLimitStates()[k]);
  }
}

void HapticNode::record(std::int64_t now_ns, const Vector6d& raw) noexcept {
  if (!ring_) return;
  rec_.cycle = counters_.cycles - 1;
  rec_.twin_step = counters_.rendering_cycles;
  rec_.wall_time_s = static_cast<double>(now_ns - start_ns_) * 1e-9;
  rec_.twin_time_s = twin_.getTime();
  const int n = twin_.getModel().getNumJoints();
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rec_.q[k] = twin_.getQ()[i];
    rec_.qd[k] = twin_.getQd()[i];
    rec_.limit[k] = static_cast<std::int8_t>(twin_.getLimitStates()[k]);
  }
  storePose(twin_.getX_RE(), rec_.X_RE);
  storePose(twin_.getX_HF_setpoint(), rec_.X_HF_setpoint);
  storePose(limiter_.getOutput(), rec_.X_HF_sent);
  storePose(reading_.X_HF, rec_.X_HF_actual);
  for (int k = 0; k < 6; ++k) {
    rec_.wrench_F_H[static_cast<std::size_t>(k)] = wrench_F_H_[k];
    rec_.raw_F_H[static_cast<std::size_t>(k)] = raw[k];
  }
  rec_.step_status = static_cast<std::uint8_t>(twin_.getLastStepStatus());
  const ContactReport& contact = twin_.getEngine().getContactReport();  // filled by the step
  rec_.contact_count = contact.count;
  rec_.contact_max_penetration_m = contact.max_penetration_m;
  rec_.contact_normal_force_N = contact.normal_force_N;
  rec_.node_state = static_cast<std::uint8_t>(state_);
  rec_.sensor_status = static_cast<std::uint8_t>(conditioner_.getStatus());
  if (!ring_->push(rec_)) ++counters_.records_dropped;
}

std::uint64_t countRealtimeSteps(double duration_s, double rate_hz) {
  if (std::isfinite(duration_s) && duration_s <= 0.0) return 0;  // until stopped
  return countSteps(duration_s, 1.0 / rate_hz,
                    "node duration at " + std::to_string(rate_hz) + " Hz", StepRounding::kNearest,
                    kMaxRealtimeSteps);
}

void runRealtime(HapticNode& node, const std::atomic<bool>& stop, double duration_s,
                 CycleStats& stats) {
  // The duration counts twin steps, so a session of d seconds is exactly d * rate steps however
  // long the twin was frozen or the machine stalled. Refused here, before the first cycle.
  runRealtimeCycles(node, stop, countRealtimeSteps(duration_s, node.getParameters().rate_hz),
                    stats);
}

void runRealtimeCycles(HapticNode& node, const std::atomic<bool>& stop, std::uint64_t steps,
                       CycleStats& stats) {
  PeriodicClock clock(stats.getPeriod_ns(), 10,
                      static_cast<std::int64_t>(node.getParameters().spin_s * 1e9));
  clock.start();
  for (;;) {
    const std::int64_t deadline = clock.waitNext();
    const std::int64_t wake = monotonicNow_ns();
    node.cycle(wake);
    stats.add(deadline, wake, monotonicNow_ns());
    if (stop.load(std::memory_order_relaxed) || node.hasConnectTimedOut()) break;
    if (steps > 0 && node.getCounters().rendering_cycles >= steps) break;
  }
  // A few last cycles tell the device that the node stops, with the setpoint held (several, so
  // that one lost datagram does not hide it).
  node.requestStop();
  for (int k = 0; k < 5; ++k) {
    const std::int64_t deadline = clock.waitNext();
    const std::int64_t wake = monotonicNow_ns();
    node.cycle(wake);
    stats.add(deadline, wake, monotonicNow_ns());
  }
  stats.addSkippedCycles(clock.getNumSkipped());
}

}  // namespace haptictwin
