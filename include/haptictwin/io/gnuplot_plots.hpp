// PNG plots in the paper's style, drawn by gnuplot (installed by tools/install-deps.sh): the
// script and its data are written next to the PNG, so a plot can be re-drawn or edited.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

/// Joint trajectories from a trajectory CSV (docs/csv-schema.md): one panel per joint, the
/// limits as dashed lines, the steps at a limit marked (paper Figs. 5 and 6). Returns false, with
/// the reason in *why, when gnuplot is missing or fails.
bool plotJointTrajectories(const std::string& csv_path, const std::string& png_path,
                           const RobotModel& model, const std::string& title, std::string* why);

/// The y-range [first, second] of a joint's panel (rad or m): the data's range [q_min, q_max]
/// and the joint's limits (when it has position limits), padded by kPlotRangePadding of the
/// span on each side, so that no limit line lies on the frame (SCARA joint3's [0, 0.2] m was
/// the autoscaled range and its limits could not be seen). A zero span is padded by
/// kPlotRangePadding of max(|end|, 1).
std::pair<double, double> jointPlotYRange(double q_min, double q_max, const Joint& joint);

/// Fraction of a panel's span added below and above its data and limits.
inline constexpr double kPlotRangePadding = 0.05;

/// One tracking-error sample series: a label (e.g. "F_max = 10 N") and its errors.
struct TrackingErrorSeries {
  std::string label;
  std::vector<double> translation_m;
  std::vector<double> rotation_rad;
};

/// Distributions of the tracking error between the haptic robot's setpoint and actual pose,
/// one curve per series, translation (mm) and rotation (deg) side by side (paper Fig. 7).
bool plotTrackingErrors(const std::vector<TrackingErrorSeries>& series, const std::string& png_path,
                        const std::string& title, std::string* why);

}  // namespace haptictwin
