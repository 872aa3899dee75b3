#include "haptictwin/io/wrench_log_replay.hpp"

namespace haptictwin {

Vector6d WrenchLogReplay::at(double t_s) noexcept {
  while (next_ < rows_.size() && rows_[next_].time_s <= t_s) ++next_;
  Vector6d w = Vector6d::Zero();  // before the first sample: no wrench
  if (next_ == 0) return w;
  const TimedRow& a = rows_[next_ - 1];
  for (int i = 0; i < 6; ++i) w[i] = a.values[static_cast<std::size_t>(i)];
  if (interpolation_ == WrenchLogInterpolation::kLinear && next_ < rows_.size()) {
    const TimedRow& b = rows_[next_];
    const double s = (t_s - a.time_s) / (b.time_s - a.time_s);
    for (int i = 0; i < 6; ++i) {
      w[i] = (1 - s) * a.values[static_cast<std::size_t>(i)] +
             s * b.values[static_cast<std::size_t>(i)];
    }
  }
  return w;
}

}  // namespace haptictwin
