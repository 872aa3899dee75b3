#include "option_ranges.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/model_limits.hpp"
#include "haptictwin/node/link_session.hpp"
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/visual/web_view_server.hpp"

namespace haptictwin::app {
namespace {}  // namespace

std::string describeRange(const OptionRange& r) {
  std::string text =
      (r.min_open ? "(" : "[") + shortestText(r.min) + ", " + shortestText(r.max) + "]";
  if (*r.unit) text += std::string(" ") + r.unit;
  if (r.zero_means_default) text += " (or 0: the default)";
  return text;
}

namespace {

// Magnitudes far beyond any haptic device or robot twin, but far below overflow in the products
// the twin forms (m * a, d * v): what they catch is a slip of the exponent, not a design choice.
constexpr double kBig = 1e6;

const std::map<std::string, OptionRange>& ranges() {
  static const std::map<std::string, OptionRange> table = {
      {"scale", {kMinModelScale, kMaxModelScale, false, true, ""}},  // the loader's bound
      {"m-main", {0.0, kBig, true, false, "kg"}},
      {"m-other", {0.0, kBig, true, false, "kg"}},
      {"I-main", {0.0, kBig, true, false, "kg m^2"}},
      {"I-other", {0.0, kBig, true, false, "kg m^2"}},
      {"d-joint", {0.0, kBig, false, false, "N m s/rad (N s/m)"}},
      {"d-cart-p", {0.0, kBig, false, false, "N s/m"}},
      {"d-cart-theta", {0.0, kBig, false, false, "N m s/rad"}},
      {"max-force", {0.0, kBig, true, false, "N"}},
      {"max-moment", {0.0, kBig, true, false, "N m"}},
      // The contact law (docs/contact.md): stiffness in N/m^3 spans metals' 1e12 Pa/m; friction
      // coefficients beyond 10 and speeds beyond 10 m/s are slips of the exponent.
      {"contact-stiffness", {0.0, 1e13, true, false, "N/m^3"}},
      {"contact-dissipation", {0.0, kBig, false, false, "s/m"}},
      {"contact-mu-static", {0.0, 10.0, false, false, ""}},
      {"contact-mu-dynamic", {0.0, 10.0, false, false, ""}},
      {"contact-mu-viscous", {0.0, kBig, false, false, "s/m"}},
      {"contact-transition-velocity", {0.0, 10.0, true, false, "m/s"}},
      {"contact-mesh-resolution", {0.0, 1.0, true, false, "m"}},
      {"robot-frequency", {0.0, 1e4, true, false, "Hz"}},
      {"robot-damping-ratio", {0.0, 100.0, false, false, ""}},
      {"robot-delay", {0.0, kMaxTransportDelay_ms, false, false, "ms"}},  // the robot's bound
      {"sensor-noise-force", {0.0, kBig, false, false, "N"}},
      {"sensor-noise-moment", {0.0, kBig, false, false, "N m"}},
      {"hand-stiffness", {0.0, kBig, false, false, "N/m"}},
      {"hand-rot-stiffness", {0.0, kBig, false, false, "N m/rad"}},
      {"hand-damping", {0.0, kBig, false, false, "N s/m"}},
      {"hand-rot-damping", {0.0, kBig, false, false, "N m s/rad"}},
      {"max-hand-force", {0.0, kBig, true, false, "N"}},
      {"max-hand-moment", {0.0, kBig, true, false, "N m"}},
      {"release", {0.0, 1e300, false, false, "s"}},
      {"random-amplitude", {0.0, 10.0, false, false, "m"}},
      {"random-rot-amplitude", {0.0, M_PI, false, false, "rad"}},
      {"random-bandwidth", {0.05, 1e3, true, false, "Hz"}},
      {"waypoint-tolerance", {0.0, kBig, false, false, "rad or m"}},
      // haptictwin-program (docs/program.md): the start time and the waits bounded so that
      // every time stays far inside int64 ns (an hour is 3.6e12 ns)
      {"tolerance", {0.0, kBig, false, false, "rad or m"}},
      {"max-velocity", {0.0, 1e6, true, true, "rad/s or m/s"}},
      {"velocity-scale", {0.0, 1.0, true, false, ""}},
      {"acceleration-scale", {0.0, 1.0, true, false, ""}},
      {"start-time", {0.0, 3600.0, false, false, "s"}},
      // the waits: publishJointTrajectory's own bound
      {"ros2-match-timeout", {0.0, kMaxRos2Timeout_s, true, false, "s"}},
      {"ros2-ack-timeout", {0.0, kMaxRos2Timeout_s, true, false, "s"}},
      // the haptic robot's IK (haptictwin-fit, the node's reachability check; docs/fit.md): a
      // tolerance beyond a millimetre would call a pose reachable that is not; a condition
      // number below 1 does not exist
      {"ik-tolerance", {0.0, 1e-3, true, false, "m and rad"}},
      {"ik-joint-margin", {0.0, kBig, false, false, "rad or m"}},
      {"ik-max-condition", {1.0, 1e300, false, false, ""}},
      // haptictwin-fit's search: a resolution above a metre or a half turn searches nothing
      {"target-coverage", {0.0, 1.0, true, false, ""}},
      {"search-resolution", {0.0, 1.0, true, false, "m"}},
      {"search-resolution-yaw", {0.0, M_PI, true, false, "rad"}},
      // haptictwin-run's scripted wrench
      {"force-amplitude", {0.0, kBig, false, false, "N"}},
      {"moment-amplitude", {0.0, kBig, false, false, "N m"}},
      {"push", {-kBig, kBig, false, false, "N or N m"}},
      // the node and haptictwin-device-sim: a loop of 1 Hz to 10 kHz (the node's cycle is
      // measured at 20 us, docs/node.md), for at most kMaxRunTime_s (0: until a signal)
      {"rate", {1.0, kMaxRealtimeRate_hz, false, false, "Hz"}},
      {"duration", {0.0, kMaxRunTime_s, false, false, "s"}},
      {"setpoint-timeout", {0.0, 60.0, true, false, "s"}},
      {"loss", {0.0, 1.0, false, false, ""}},
      {"duplicate", {0.0, 1.0, false, false, ""}},
      {"reorder", {0.0, 1.0, false, false, ""}},
      {"malformed", {0.0, 1.0, false, false, ""}},
      {"outage-at", {-kBig, kBig, false, false, "s"}},
      {"outage-for", {0.0, kBig, false, false, "s"}},
      {"restart-at", {-kBig, kBig, false, false, "s"}},
      {"session-timeout", {0.0, kMaxSessionTimeout_s, true, false, "s"}},
      // the node: loop, sensor conditioning, safety (NodeParameters::validate also checks the
      // relations: spin below one cycle, the watchdog at least one, deadband < saturation <
      // rejection). Time and motion bounds are far beyond any haptic robot: a watchdog or a hold
      // longer than that, or a step or speed limit larger, would disable the guard, not tune it.
      {"spin", {0.0, 1.0, false, false, "s"}},
      {"tare", {0.0, 60.0, false, false, "s"}},
      {"tare-max-spread-force", {0.0, kBig, true, false, "N"}},
      {"tare-max-spread-moment", {0.0, kBig, true, false, "N m"}},
      {"cutoff", {0.0, 1e4, false, false, "Hz"}},
      {"deadband-force", {0.0, kBig, false, false, "N"}},
      {"deadband-moment", {0.0, kBig, false, false, "N m"}},
      {"saturate-force", {0.0, kBig, true, false, "N"}},
      {"saturate-moment", {0.0, kBig, true, false, "N m"}},
      {"reject-force", {0.0, kBig, true, false, "N"}},
      {"reject-moment", {0.0, kBig, true, false, "N m"}},
      {"max-hold", {0.0, 60.0, false, false, "s"}},
      {"watchdog", {0.0, 10.0, true, false, "s"}},
      {"connect-timeout", {0.0, 3600.0, true, false, "s"}},
      {"max-step", {0.0, 1.0, true, false, "m"}},
      {"max-step-rot", {0.0, M_PI, true, false, "rad"}},
      {"max-speed", {0.0, 10.0, true, false, "m/s"}},
      {"max-speed-rot", {0.0, 100.0, true, false, "rad/s"}},
      {"ramp-speed", {0.0, 1.0, true, false, "m/s"}},
      {"ramp-speed-rot", {0.0, 10.0, true, false, "rad/s"}},
      {"ramp-tolerance", {0.0, 1.0, true, false, "m"}},
      {"ramp-tolerance-rot", {0.0, M_PI, true, false, "rad"}},
      {"max-tracking-lag", {0.0, 4.0, false, false, "s"}},
      {"max-pose-jump", {0.0, 1.0, true, true, "m"}},
      {"max-pose-jump-rot", {0.0, M_PI, true, true, "rad"}},
      {"reconnect-timeout", {0.0, kMaxReconnectTimeout_s, true, true, "s"}},
      // the node's ROS 2 device: the pose's age bounded as the watchdog; the viewers' rate as
      // the loop's (0: every cycle)
      {"ros2-max-pose-age", {0.0, 10.0, true, false, "s"}},
      {"ros2-viewer-rate", {0.0, kMaxRealtimeRate_hz, false, false, "Hz"}},
      // the views: how long they stay open after a session
      {"hold", {0.0, 86400.0, false, false, "s"}},
      {"web-idle-timeout", {0.0, kMaxWebTimeout_s, true, false, "s"}},
  };
  return table;
}

}  // namespace

const OptionRange* findOptionRange(const std::string& option) {
  const auto it = ranges().find(option);
  return it == ranges().end() ? nullptr : &it->second;
}

void checkOptionValue(const std::string& option, double value) {
  const OptionRange* r = findOptionRange(option);
  if (r == nullptr) throw std::logic_error("option_ranges: no range for --" + option);
  try {
    checkInRange(*r, value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--" + option + ": " + e.what());
  }
}

void checkInRange(const OptionRange& r, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(shortestText(value) +
                                " is not a finite number (accepted: " + describeRange(r) + ")");
  }
  if (r.zero_means_default && value == 0.0) return;
  const bool above_min = r.min_open ? value > r.min : value >= r.min;
  if (!above_min || value > r.max) {
    throw std::invalid_argument(shortestText(value) + (*r.unit ? std::string(" ") + r.unit : "") +
                                " is outside the accepted range " + describeRange(r));
  }
}

unsigned long long parseCount(const std::string& option, const std::string& text,
                              unsigned long long min, unsigned long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  const std::string prefix = option.empty() ? "" : "--" + option + ": ";  // "": the caller names it
  unsigned long long v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto res = std::from_chars(b, e, v);  // digits only: no sign, no point, no exponent
  if (text.empty() || res.ptr != e ||
      (res.ec != std::errc() && res.ec != std::errc::result_out_of_range)) {
    throw std::invalid_argument(prefix + quoteInput(text) +
                                " is not a whole number (accepted: " + range + ")");
  }
  if (res.ec == std::errc::result_out_of_range || v < min || v > max) {
    throw std::invalid_argument(prefix + quoteInput(text) + " is outside the accepted range " +
                                range);
  }
  return v;
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) {
    throw std::invalid_argument("--shard: expected i/N (0 <= i < N), got " + quoteInput(text));
  }
  Shard s;
  s.count = static_cast<unsigned>(parseCount("shard", text.substr(slash + 1), 1, kMaxShards));
  s.index = static_cast<unsigned>(parseCount("shard", text.substr(0, slash), 0, kMaxShards - 1));
  if (s.index >= s.count) {
    throw std::invalid_argument("--shard: " + quoteInput(text) + ": the index " +
                                std::to_string(s.index) + " must be below the count " +
                                std::to_string(s.count) + " (shards are 0 to N-1)");
  }
  return s;
}

}  // namespace haptictwin::app
