#include "haptictwin/io/gnuplot_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/gnuplot_run.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

std::vector<std::string> readHeader(const std::string& csv) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::istringstream s(line);
  std::string c;
  while (std::getline(s, c, ',')) cols.push_back(c);
  return cols;
}

int columnOf(const std::vector<std::string>& cols, const std::string& name) {
  auto it = std::find(cols.begin(), cols.end(), name);
  return it == cols.end() ? -1 : static_cast<int>(it - cols.begin()) + 1;  // gnuplot: 1-based
}

// The smallest and largest finite value of each 1-based column of `columns` below the header,
// or (+inf, -inf) for a column with none. One pass over the file for all of them: a 300 s
// trajectory is read once, not once per joint.
std::vector<std::pair<double, double>> columnRanges(const std::string& csv,
                                                    const std::vector<int>& columns) {
  std::vector<std::pair<double, double>> ranges(columns.size(), {HUGE_VAL, -HUGE_VAL});
  const int last = columns.empty() ? 0 : *std::max_element(columns.begin(), columns.end());
  std::vector<double> fields;  // 1-based column c at fields[c - 1]
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    fields.assign(static_cast<std::size_t>(last), NAN);
    std::size_t begin = 0;
    for (int c = 1; c <= last && begin != std::string::npos; ++c) {
      fields[static_cast<std::size_t>(c - 1)] = std::strtod(line.c_str() + begin, nullptr);
      begin = line.find(',', begin);
      if (begin != std::string::npos) ++begin;
    }
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const double v = fields[static_cast<std::size_t>(columns[k] - 1)];
      if (std::isfinite(v)) {
        ranges[k].first = std::min(ranges[k].first, v);
        ranges[k].second = std::max(ranges[k].second, v);
      }
    }
  }
  return ranges;
}

}  // namespace

std::pair<double, double> jointPlotYRange(double q_min, double q_max, const Joint& joint) {
  double lo = q_min, hi = q_max;
  if (joint.hasPositionLimits()) {
    lo = std::min(lo, joint.lower);
    hi = std::max(hi, joint.upper);
  }
  if (!(lo <= hi)) lo = hi = 0.0;  // no data and no limits
  const double span = hi - lo > 0.0 ? hi - lo : std::max({std::abs(lo), std::abs(hi), 1.0});
  return {lo - kPlotRangePadding * span, hi + kPlotRangePadding * span};
}

bool plotJointTrajectories(const std::string& csv, const std::string& png, const RobotModel& model,
                           const std::string& title, std::string* why) {
  const std::vector<std::string> cols = readHeader(csv);
  const int n = model.getNumJoints();
  std::vector<int> q_columns, limit_columns;
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.getJoint(i);
    q_columns.push_back(columnOf(cols, "q_" + j.name));
    limit_columns.push_back(columnOf(cols, "limit_" + j.name));
    if (q_columns.back() < 0 || limit_columns.back() < 0) {
      if (why) *why = csv + ": no q_/limit_ column for joint " + quoteInput(j.name);
      return false;
    }
  }
  const std::vector<std::pair<double, double>> q_ranges = columnRanges(csv, q_columns);
  std::ostringstream gp;  // every number in shortest round-trip form (shortestText)
  gp << "set terminal pngcairo size 1000," << (170 * n + 70) << " font ',9'\n"
     << "set output '" << gnuplotQuoted(png) << "'\n"
     << "set datafile separator ','\n"
     << "set multiplot layout " << n << ",1 title '" << gnuplotQuoted(title) << "' noenhanced\n"
     << "set grid\nset key off\nset lmargin 12\n";
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.getJoint(i);
    const int qc = q_columns[static_cast<std::size_t>(i)];
    const int lc = limit_columns[static_cast<std::size_t>(i)];
    const auto [q_min, q_max] = q_ranges[static_cast<std::size_t>(i)];
    const auto [y_lo, y_hi] = jointPlotYRange(q_min, q_max, j);
    gp << "set yrange [" << shortestText(y_lo) << ":" << shortestText(y_hi) << "]\n"
       << "set ylabel '" << gnuplotQuoted(j.name) << " ("
       << (j.type == JointType::kPrismatic ? "m" : "rad") << ")' noenhanced\n"
       << "set xlabel '" << (i + 1 == n ? "t (s)" : "") << "'\n"
       << "plot '" << gnuplotQuoted(csv) << "' every ::1 using 1:" << qc
       << " with lines lw 1.5 lc rgb '#1f77b4', '' every ::1 using 1:($" << lc << " != 0 ? $" << qc
       << " : 1/0) with points pt 7 ps 0.25 lc rgb '#d62728'";
    if (j.hasPositionLimits()) {
      gp << ", " << shortestText(j.lower) << " with lines dt 2 lc rgb 'black', "
         << shortestText(j.upper) << " with lines dt 2 lc rgb 'black'";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  const std::string script = png + ".gp";
  writeFileAtomically(script, [&](std::ostream& out) { out << gp.str(); });
  return runGnuplot(script, why);
}

bool plotTrackingErrors(const std::vector<TrackingErrorSeries>& series, const std::string& png,
                        const std::string& title, std::string* why) {
  // Normalised histograms (probability density) on shared bins, one column per series.
  constexpr int kBins = 60;
  double max_p = 0.0, max_r = 0.0;
  for (const auto& s : series) {
    for (double e : s.translation_m) max_p = std::max(max_p, e * 1e3);
    for (double e : s.rotation_rad) max_r = std::max(max_r, e * 180.0 / M_PI);
  }
  max_p = std::max(max_p, 1e-6);
  max_r = std::max(max_r, 1e-6);
  auto histogram = [&](const std::vector<double>& v, double scale, double max) {
    std::vector<double> h(kBins, 0.0);
    for (double e : v) {
      const int b = std::min(kBins - 1, static_cast<int>(e * scale / max * kBins));
      h[static_cast<size_t>(b)] += 1.0;
    }
    const double width = max / kBins;
    for (double& x : h) x /= std::max<size_t>(1, v.size()) * width;
    return h;
  };
  std::ostringstream data;
  data.precision(10);
  std::vector<std::vector<double>> hp, hr;
  for (const auto& s : series) {
    hp.push_back(histogram(s.translation_m, 1e3, max_p));
    hr.push_back(histogram(s.rotation_rad, 180.0 / M_PI, max_r));
  }
  for (int b = 0; b < kBins; ++b) {
    data << (b + 0.5) * max_p / kBins << ' ' << (b + 0.5) * max_r / kBins;
    for (size_t k = 0; k < series.size(); ++k) {
      data << ' ' << hp[k][static_cast<size_t>(b)] << ' ' << hr[k][static_cast<size_t>(b)];
    }
    data << '\n';
  }
  const std::string data_path = png + ".dat";
  writeFileAtomically(data_path, [&](std::ostream& out) { out << data.str(); });
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,420 font ',10'\n"
     << "set output '" << gnuplotQuoted(png) << "'\n"
     << "set multiplot layout 1,2 title '" << gnuplotQuoted(title) << "' noenhanced\n"
     << "set grid\nset key top right\nset style data lines\n";
  for (int panel = 0; panel < 2; ++panel) {
    gp << "set xlabel '"
       << (panel == 0 ? "translational error |p_{H*} - p_H| (mm)" : "rotational error (deg)")
       << "'\nset ylabel 'probability density (1/" << (panel == 0 ? "mm" : "deg") << ")'\n"
       << "plot ";
    for (size_t k = 0; k < series.size(); ++k) {
      gp << (k ? ", " : "") << "'" << gnuplotQuoted(data_path) << "' using " << (panel + 1) << ":"
         << (3 + 2 * k + panel) << " lw 2 title '" << gnuplotQuoted(series[k].label)
         << "' noenhanced";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  const std::string script = png + ".gp";
  writeFileAtomically(script, [&](std::ostream& out) { out << gp.str(); });
  return runGnuplot(script, why);
}

}  // namespace haptictwin
