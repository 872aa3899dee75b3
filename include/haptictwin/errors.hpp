// Exceptions thrown by HapticTwin. Every message names what is wrong and where (file, line,
// joint, value). Nothing in a per-cycle path throws; these come from set-up calls only.
#pragma once

#include <stdexcept>
#include <string>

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

/// Invalid twin parameters (negative mass, non-finite damping, ...).
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace haptictwin
