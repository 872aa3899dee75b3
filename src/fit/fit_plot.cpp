#include "haptictwin/fit/fit_plot.hpp"

#include <sstream>

#include "haptictwin/io/gnuplot_run.hpp"

namespace haptictwin {

bool plotFitPositions(const FitResult& result, const std::string& title, std::string* png,
                      std::string* why) {
  const std::size_t n = result.samples.size();
  const std::size_t every =
      n > kMaxFitPlotPoints ? (n + kMaxFitPlotPoints - 1) / kMaxFitPlotPoints : 1;
  // One data block per kind, so each gets its own colour and key entry.
  static const Reach kinds[4] = {Reach::kReachable, Reach::kNearSingular, Reach::kJointLimits,
                                 Reach::kOutOfReach};
  static const char* colours[4] = {"#2ca02c", "#ff7f0e", "#1f77b4", "#d62728"};
  std::ostringstream gp;
  gp.precision(6);
  gp << "set terminal pngcairo size 1200,560 font ',10'\n";
  std::size_t shown[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    gp << "$k" << k << " << EOD\n";
    for (std::size_t i = 0; i < n; i += every) {
      const FitSample& s = result.samples[i];
      if (s.ik.reach != kinds[k]) continue;
      const Eigen::Vector3d& p = s.X_RE.translation();
      gp << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      ++shown[k];
    }
    if (shown[k] == 0) gp << "NaN NaN NaN\n";  // an empty block would be an error
    gp << "EOD\n";
  }
  std::ostringstream heading;
  heading.precision(3);
  heading << title << ": " << 100.0 * result.coverage() << " % of " << n << " E poses reachable";
  gp << "set multiplot layout 1,2 title '" << gnuplotQuoted(heading.str()) << "' noenhanced\n"
     << "set grid\nset size ratio -1\nset key outside bottom center horizontal\n";
  for (int panel = 0; panel < 2; ++panel) {
    gp << "set xlabel 'x in R (m)'\nset ylabel '" << (panel == 0 ? "y" : "z")
       << " in R (m)'\nset title '" << (panel == 0 ? "top view" : "side view") << "'\nplot ";
    for (int k = 0; k < 4; ++k) {
      gp << (k ? ", " : "") << "$k" << k << " using 1:" << (panel == 0 ? 2 : 3)
         << " with points pt 7 ps 0.35 lc rgb '" << colours[k] << "' title '" << toString(kinds[k])
         << " (" << result.count[static_cast<int>(kinds[k])] << ")' noenhanced";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return runGnuplotCapturing(gp.str(), png, why);
}

}  // namespace haptictwin
