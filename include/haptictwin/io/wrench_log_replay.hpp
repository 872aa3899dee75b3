// A recorded wrench log (haptictwin-run --wrench-log, docs/batch.md) as the operator's wrench of
// each step: the sample at t is applied in the step starting at t, so that a session's log
// replays bit-exactly.
#pragma once

#include <cstddef>
#include <vector>

#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

/// How a wrench log's samples fill the time between them.
enum class WrenchLogInterpolation {
  kHold,   ///< the last sample at or before t, until the next one
  kLinear  ///< linear from the last sample at or before t to the next one (held after the last)
};

class WrenchLogReplay {
 public:
  /// `rows` (time_s increasing, values f_F_H (N), m_F_H (N m), as readTimedCsv gives them) must
  /// outlive the replay.
  WrenchLogReplay(const std::vector<TimedRow>& rows, WrenchLogInterpolation interpolation)
      : rows_(rows), interpolation_(interpolation) {}

  /// The wrench at F in H (N, N m) for the step starting at t_s (s): zero before the first
  /// sample. t_s must not decrease from one call to the next (the replay only moves forward).
  /// Allocates nothing: called once per step.
  Vector6d at(double t_s) noexcept;

 private:
  const std::vector<TimedRow>& rows_;
  WrenchLogInterpolation interpolation_;
  std::size_t next_ = 0;  ///< the first sample with time > the last t_s
};

}  // namespace haptictwin
