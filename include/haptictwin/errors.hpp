// Exceptions thrown by HapticTwin. Every message names what is wrong and where (file, line,
// joint, value). Nothing in a per-cycle path throws; these come from set-up calls only.
#pragma once

#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "haptictwin/io/number_text.hpp"

namespace haptictwin {

/// A robot description that cannot become a twin: malformed or invalid URDF, unknown link,
/// unsupported joint in the chain, bad limits or axes.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A joint configuration that does not fit the model: wrong size, NaN/Inf, or a joint outside
/// its limits (when clamping was not requested).
class ConfigurationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A joint of an initial configuration outside its limits, clamping not requested. what() is
/// problem() and the library's fix ("give a position inside the limits, or clamp it:
/// OutOfLimits::kClamp"); an app puts its own option names after problem() instead.
class OutOfLimitsError : public ConfigurationError {
 public:
  explicit OutOfLimitsError(const std::string& problem)
      : ConfigurationError(problem +
                           ": give a position inside the limits, or clamp it onto the nearest "
                           "limit (OutOfLimits::kClamp)"),
        problem_(problem) {}
  /// "source: joint 'j': initial position 5 is outside its limits [-1, 1]", without a fix.
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

/// Invalid twin parameters (negative mass, non-finite damping, ...).
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How a validate() names a parameter in its errors. Empty (the default, for library users): the
/// field's C++ name ("reject_force_N"); the apps pass one that names the option a user typed
/// ("--reject-force"), so that no error shows a C++ field.
using ParameterNamer = std::function<std::string(const std::string& field)>;

/// "reject_force_N 1000 N" (or "--reject-force 1000 N" through `name`): a parameter and its value
/// (shortest form, as typed: 1000, not 1000.000000) with its unit ("" for none).
inline std::string describeParameter(const ParameterNamer& name, const std::string& field,
                                     double value, const std::string& unit) {
  return (name ? name(field) : field) + " " + shortestText(value) +
         (unit.empty() ? "" : " " + unit);
}

/// Throws ParameterError "<kind> <field> <value> <unit>: must be positive and finite" (without
/// `kind` when `name` names it for a user: "--ramp-speed -1 m/s: must be ...") unless it is.
inline void requirePositiveParameter(const ParameterNamer& name, const char* kind,
                                     const std::string& field, double value,
                                     const std::string& unit) {
  if (!(value > 0.0 && value <= std::numeric_limits<double>::max())) {
    throw ParameterError((name ? std::string() : std::string(kind) + " ") +
                         describeParameter(name, field, value, unit) +
                         ": must be positive and finite");
  }
}

}  // namespace haptictwin
