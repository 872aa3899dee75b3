// The engines' clock: the step lengths summed with Kahan compensation, so that 10000 steps of
// 1 ms read 10 s exactly (the forces do not depend on time, so Simbody's own clock only sets the
// step length).
#pragma once

namespace haptictwin::detail {

class KahanClock {
 public:
  /// Starts at time_s (s), without compensation.
  void reset(double time_s) {
    time_s_ = time_s;
    compensation_s_ = 0.0;
  }

  /// Adds one step of dt_s (s).
  void advance(double dt_s) {
    const double y = dt_s - compensation_s_;
    const double t = time_s_ + y;
    compensation_s_ = (t - time_s_) - y;
    time_s_ = t;
  }

  double getTime() const { return time_s_; }

 private:
  double time_s_ = 0.0;
  double compensation_s_ = 0.0;  // the low-order part lost by the last addition (s)
};

}  // namespace haptictwin::detail
