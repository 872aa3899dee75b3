// The option table of each parameter struct the apps share (option_table.hpp): the model, the
// twin's parameters, placement and engine (TwinOptions), the simulated haptic robot, the
// simulated operator's hand and its motion, and the hand's release time. Each tool builds its
// options from these and its own table (closed_loop_app, node_app, batch_job, run_options).
#pragma once

#include <string>
#include <vector>

#include "app_options.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "option_table.hpp"
#include "simulation_options.hpp"

namespace haptictwin::app {

/// --model, --urdf, --base, --tip, --scale, --q0, --clamp-initial.
const OptionTable<ModelOptions>& modelOptionTable();
/// The twin parameters a user sets: --m-main ... --d-cart-theta, --max-force, --max-moment.
const OptionTable<TwinParameters>& twinParameterTable();
/// The model, the twin parameters, --X_HR, --X_EF and --engine.
const OptionTable<TwinOptions>& twinOptionTable();
/// --robot-frequency, --robot-damping-ratio, --robot-delay, --sensor-noise-*, --sensor-bias,
/// --sensor-seed.
const OptionTable<HapticRobotParameters>& hapticRobotTable();
/// --hand-stiffness, --hand-rot-stiffness, --hand-damping, --hand-rot-damping, --max-hand-force,
/// --max-hand-moment (the release is a ReleaseTime of the session: releaseEntry).
const OptionTable<OperatorParameters>& operatorTable();
/// --target, --waypoint, --random-amplitude, --random-rot-amplitude, --random-bandwidth, --seed.
const OptionTable<HandMotionOptions>& handMotionTable();

/// When the hand (or the scripted operator) lets go: at a time (s), never, or at a fraction of
/// the session's duration ("80%"). One parser for every tool; each keeps its own default.
struct ReleaseTime {
  double time_s = std::numeric_limits<double>::infinity();  ///< when fraction < 0 (s)
  double fraction = -1.0;                                   ///< of the duration, in [0, 1]
  /// The release time (s) in a session of duration_s (s).
  double resolve(double duration_s) const {
    return fraction >= 0.0 ? fraction * duration_s : time_s;
  }
  static ReleaseTime never() { return {}; }
  static ReleaseTime atFraction(double f) { return {0.0, f}; }
};
/// "12.5" (s, >= 0), "never" or "80%" (0 to 100 % of the duration). A negative time is refused
/// saying what to write instead. Throws std::invalid_argument without naming the option.
ReleaseTime parseReleaseTime(const std::string& text);
/// r.resolve(duration_s) for a tool whose --duration 0 means "until a signal": a percentage is
/// refused there (std::invalid_argument naming --release and what to give instead).
double releaseTimeIn(const ReleaseTime& r, double duration_s);
/// The text parseReleaseTime reads back: "never", "80%" or the time in s.
std::string releaseText(const ReleaseTime& r);

template <class S>
OptionEntry<S> releaseEntry(ReleaseTime S::*m, const char* member, const char* help) {
  OptionEntry<S> e =
      makeEntry<S>("release", member, "s, never, or % of the duration", help, OptionKind::kRelease);
  e.set = [m](S& s, const std::string& t) { s.*m = parseReleaseTime(t); };
  e.get = [m](const S& s) { return releaseText(s.*m); };
  e.shown = e.get;
  return e;
}

/// "10,20 inf": limits (parseLimitOption each), at least one.
std::vector<double> parseLimitList(const std::string& text, const OptionRange* range);
std::string exactText(const std::vector<double>& limits);

/// A list of limits, one session each: "10,20,40,inf", each read as limitEntry reads one (the
/// range of `key`); the closed-loop apps' --max-hand-force and --max-hand-moment.
template <class S>
OptionEntry<S> limitListEntry(const char* key, std::vector<double> S::*m, const char* member,
                              const char* unit, const char* help) {
  OptionEntry<S> e = makeEntry<S>(key, member, unit, help, OptionKind::kLimit);
  e.range = findOptionRange(key);
  e.set = [m, r = e.range](S& s, const std::string& t) { s.*m = parseLimitList(t, r); };
  e.get = [m](const S& s) { return exactText(s.*m); };
  e.shown = e.get;
  return e;
}

/// `table` without the entries of `keys` (a tool that replaces them with its own).
template <class S>
OptionTable<S> without(OptionTable<S> table, const std::vector<std::string>& keys) {
  table.erase(std::remove_if(table.begin(), table.end(),
                             [&](const OptionEntry<S>& e) {
                               return std::find(keys.begin(), keys.end(), e.key) != keys.end();
                             }),
              table.end());
  return table;
}

}  // namespace haptictwin::app
