#include "haptictwin/sim/scripted_wrench.hpp"

#include <cmath>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {

WrenchProfileKind parseWrenchProfileKind(const std::string& name) {
  if (name == "tour") return WrenchProfileKind::kTour;
  if (name == "push") return WrenchProfileKind::kPush;
  if (name == "zero") return WrenchProfileKind::kZero;
  throw std::invalid_argument("unknown wrench profile " + quoteInput(name) +
                              " (known: tour, push, zero)");
}

const char* toString(WrenchProfileKind kind) {
  switch (kind) {
    case WrenchProfileKind::kTour:
      return "tour";
    case WrenchProfileKind::kPush:
      return "push";
    case WrenchProfileKind::kZero:
      return "zero";
  }
  return "unknown";
}

Vector6d ScriptedWrench::calcWrench_F_H(double t) const noexcept {
  Vector6d w = Vector6d::Zero();
  if (kind == WrenchProfileKind::kZero || t >= release_time_s || t < 0.0) return w;
  constexpr double kFadeIn_s = 0.5;
  constexpr double kTwoPi = 6.283185307179586;
  // Smooth (C1) fade-in so the operator does not hit the handle with a step.
  const double s = t >= kFadeIn_s ? 1.0 : 0.5 - 0.5 * std::cos(kTwoPi * 0.5 * t / kFadeIn_s);
  if (kind == WrenchProfileKind::kPush) return s * push;
  static constexpr double kPeriods[6] = {5.0, 7.0, 3.3, 4.1, 6.3, 2.9};
  static constexpr double kPhases[6] = {0.0, 1.0, 2.0, 0.0, 1.0, 2.0};
  for (int k = 0; k < 6; ++k) {
    const double amplitude = k < 3 ? force_amplitude_N : moment_amplitude_Nm;
    w[k] = s * amplitude * std::sin(kTwoPi * t / kPeriods[k] + kPhases[k]);
  }
  return w;
}

}  // namespace haptictwin
