// One PNG that shows what retiming did: a panel per joint, its velocity before and after retiming
// as steps over the same x, the recording's time of each waypoint from the first (s), so that
// both curves are aligned on the path and the reduction shows where it happens; the limit +-max
// as dashed lines, the retimed segments shaded at their recording times, the program's duration
// before -> after in the title. Drawn by gnuplot as the other plots are
// (gnuplot_plots.hpp); the script and data are written beside it for re-drawing.
#pragma once

#include <string>
#include <vector>

#include "haptictwin/program/joint_limits.hpp"
#include "haptictwin/program/retiming.hpp"

namespace haptictwin {

/// The plot's files, all staged and published by the caller with the other outputs: the PNG's
/// bytes are gnuplot's standard output, so nothing is written at `png_path` by gnuplot itself.
struct VelocityPlotFiles {
  std::string png;     ///< the PNG bytes
  std::string script;  ///< the gnuplot script (<png>.gp), reading `data` from <png>.dat
  std::string data;    ///< the data the script reads
};

/// Renders the plot of `before` and `retimed`, for `png_path` (the script names
/// <png_path>.dat). `model`, when given, names each panel's unit (rad/s or m/s by joint type;
/// without it "rad/s or m/s"). Returns false with the reason in *why when gnuplot is missing or
/// fails, or a program has fewer than 2 points. Throws std::invalid_argument when `retimed` does
/// not hold `before`'s joints and points, or a joint has no entry in `limits`.
bool renderVelocityPlot(const JointProgram& before, const RetimedProgram& retimed,
                        const std::vector<ProgramJointLimit>& limits, const std::string& png_path,
                        const std::string& title, VelocityPlotFiles* files, std::string* why,
                        const RobotModel* model = nullptr);

}  // namespace haptictwin
