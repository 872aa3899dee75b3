// The fit check's plot: the PR's E positions in R, top view (x, y) and side view (x, z), each
// coloured by what the haptic robot can do there (docs/fit.md). Drawn by gnuplot.
#pragma once

#include <cstddef>
#include <string>

#include "haptictwin/fit/workspace_fit.hpp"

namespace haptictwin {

/// Most points drawn: beyond it every k-th sample is (the picture is the same, the PNG small).
inline constexpr std::size_t kMaxFitPlotPoints = 20000;

/// The PNG's bytes in *png. False, with the reason in *why, when gnuplot is missing or fails.
bool plotFitPositions(const FitResult& result, const std::string& title, std::string* png,
                      std::string* why);

}  // namespace haptictwin
