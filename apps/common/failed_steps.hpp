// A session whose engine failed steps (the state was then held, docs/limits.md) has a trajectory
// that is not the robot's: the batch job and haptictwin-run fail instead of exiting 0.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/twin.hpp"

namespace haptictwin::app {

class FailedStepWatch {
 public:
  explicit FailedStepWatch(const Twin& twin) : twin_(twin) {}

  /// After each step that started at t_start_s (s): notes when the first failure happened.
  void afterStep(double t_start_s) noexcept {
    if (first_failure_s_ < 0.0 && twin_.getEngine().getNumFailedSteps() > 0) {
      first_failure_s_ = t_start_s;
    }
  }

  /// Throws std::runtime_error "<what>: the <engine> engine failed N of M steps (the first at
  /// t = ... s) ..." when any step failed; `what` (a session, a job's input path) as given, shown
  /// here through shownPath.
  void check(const std::string& what, std::uint64_t steps) const {
    const std::uint64_t failed = twin_.getEngine().getNumFailedSteps();
    if (failed == 0) return;
    throw std::runtime_error(
        shownPath(what) + ": the " + twin_.getEngine().getName() + " engine failed " +
        std::to_string(failed) + " of " + std::to_string(steps) +
        " steps (the first in the step from t = " + std::to_string(first_failure_s_) +
        " s); the state was held there, so the trajectory is not the "
        "robot's and nothing was written. A shorter dt or larger artificial "
        "inertia (docs/twin-parameters.md) keeps the step stable");
  }

 private:
  const Twin& twin_;
  double first_failure_s_ = -1.0;
};

}  // namespace haptictwin::app
