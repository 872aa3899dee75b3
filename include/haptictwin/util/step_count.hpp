// The one place that turns a duration into a number of control steps (docs/limits.md, "Batch and
// haptictwin-run"). A count derived from input time is bounded before any cast or allocation, so
// a huge, negative or non-finite duration, or a control period too small to be one, is refused
// with a message naming the value, the limit and where it came from.
#pragma once

#include <cstddef>
#include <string>

namespace haptictwin {

/// Most steps one job or session may run: 1e8 (27.8 h of simulated time at 1 kHz). Memory does
/// not grow with it (batch streams its CSV), but the output and the run time do: for a 7-joint
/// arm about 660 B of CSV and 30 us per step (measured on a 300 s replay), so 66 GB and 50 min
/// at the bound.
inline constexpr std::size_t kMaxSteps = 100'000'000;

/// Shortest control period (s): 1 us. No haptic loop runs faster, and below it a step count of
/// a realistic duration overflows kMaxSteps anyway.
inline constexpr double kMinControlPeriod_s = 1e-6;

/// Longest real-time run (s) of the node and haptictwin-device-sim (their --duration): a week of
/// wall time; longer sessions are not a use case.
inline constexpr double kMaxRunTime_s = 7 * 86400.0;
/// Highest rate (Hz) of a real-time loop (their --rate): 10 kHz.
inline constexpr double kMaxRealtimeRate_hz = 1e4;
/// Most cycles of a real-time run: kMaxRunTime_s at kMaxRealtimeRate_hz, 6.048e9, far below any
/// 64-bit counter's overflow.
inline constexpr std::size_t kMaxRealtimeSteps =
    static_cast<std::size_t>(kMaxRunTime_s * kMaxRealtimeRate_hz);

enum class StepRounding {
  kNearest,     ///< round(duration / dt): the steps that make up `duration`
  kThroughEnd,  ///< floor(duration / dt) + 1: every step up to the one that contains `duration`
};

/// Throws std::invalid_argument "<what>: dt = ... s: ..." unless dt_s is finite and in
/// [kMinControlPeriod_s, max_dt_s].
void checkControlPeriod(double dt_s, double max_dt_s, const std::string& what);

/// The number of steps of dt_s (s) in duration_s (s). Throws std::invalid_argument naming
/// `what` (an option, a file, a key), the value and the limit when the duration is not finite,
/// negative, or needs more than `max_steps` steps, or dt_s is below kMinControlPeriod_s or not
/// finite.
std::size_t countSteps(double duration_s, double dt_s, const std::string& what,
                       StepRounding rounding = StepRounding::kNearest,
                       std::size_t max_steps = kMaxSteps);

}  // namespace haptictwin
