#include "haptictwin/util/step_count.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace haptictwin {
namespace {

[[noreturn]] void refuse(const std::string& what, const std::string& why) {
  throw std::invalid_argument(what + ": " + why);
}

std::string seconds(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v << " s";
  return s.str();
}

}  // namespace

void checkControlPeriod(double dt_s, double max_dt_s, const std::string& what) {
  if (!std::isfinite(dt_s) || dt_s < kMinControlPeriod_s || dt_s > max_dt_s) {
    refuse(what, "dt = " + seconds(dt_s) +
                     " is not a control period: expected a finite value in [" +
                     seconds(kMinControlPeriod_s) + ", " + seconds(max_dt_s) + "]");
  }
}

std::size_t countSteps(double duration_s, double dt_s, const std::string& what,
                       StepRounding rounding, std::size_t max_steps) {
  if (!std::isfinite(dt_s) || dt_s < kMinControlPeriod_s) {
    refuse(what, "dt = " + seconds(dt_s) + " is below the shortest control period " +
                     seconds(kMinControlPeriod_s) + " (or not finite)");
  }
  if (!std::isfinite(duration_s)) refuse(what, seconds(duration_s) + " is not a finite duration");
  if (duration_s < 0.0)
    refuse(what, seconds(duration_s) + " is negative: expected a duration >= 0 s");
  // Compared as doubles, before any conversion: a cast of a huge ratio is undefined behaviour.
  const double periods = duration_s / dt_s;
  const double steps = rounding == StepRounding::kNearest ? std::round(periods)
                                                          // 1e-9: k * dt given as a time is in
                                                          // step k, whatever its last bit.
                                                          : std::floor(periods + 1e-9) + 1.0;
  if (!(steps <= static_cast<double>(max_steps))) {
    std::ostringstream s;
    s.precision(6);
    s << seconds(duration_s) << " at dt = " << seconds(dt_s) << " is " << steps
      << " steps, more than the limit of " << max_steps
      << " steps (docs/limits.md): split the job or use a longer dt";
    refuse(what, s.str());
  }
  return static_cast<std::size_t>(steps);
}

}  // namespace haptictwin
