#include "haptictwin/program/velocity_plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "haptictwin/io/gnuplot_plots.hpp"
#include "haptictwin/io/gnuplot_run.hpp"
#include "haptictwin/io/number_text.hpp"

namespace haptictwin {
namespace {

constexpr int kWidth_px = 1000, kPanelHeight_px = 190, kTitleHeight_px = 70;

// Joint `joint`'s velocity unit; both when there is no model or it has no such joint.
std::string velocityUnitOf(const RobotModel* model, const std::string& joint) {
  const std::optional<int> i = model ? model->findJointIndex(joint) : std::nullopt;
  return i ? velocityUnit(model->getJoint(*i).type) : "rad/s or m/s";
}

// The plot's x of each point (s): the recording's time of the waypoint from the first one
// (source_time_s), the same for both programs so that the curves are aligned on the path; the
// program's own time when the program does not carry its recording times.
std::vector<double> pathTimes(const JointProgram& program) {
  std::vector<double> x(program.numPoints());
  const bool recorded = program.source_time_s.size() == program.numPoints();
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = recorded ? program.source_time_s[k] - program.source_time_s[0] : program.time_s(k);
  }
  return x;
}

// Joint j's velocity over `program`'s segments as gnuplot steps (`x_s v`): each segment's start
// (x[k]) and velocity, then the last point holding the last segment's velocity. Returns max |v|.
double writeSteps(std::ostream& data, const JointProgram& program, std::size_t j,
                  const std::vector<double>& x) {
  double max_abs = 0.0;
  for (std::size_t k = 0; k < program.numSegments(); ++k) {
    const double v = program.segmentVelocity(k, j);
    max_abs = std::max(max_abs, std::abs(v));
    data << shortestText(x[k]) << ' ' << shortestText(v) << '\n';
  }
  const std::size_t last = program.numSegments() - 1;
  data << shortestText(x[last + 1]) << ' ' << shortestText(program.segmentVelocity(last, j))
       << '\n';
  return max_abs;
}

const ProgramJointLimit& limitOf(const std::vector<ProgramJointLimit>& limits,
                                 const std::string& joint) {
  for (const ProgramJointLimit& limit : limits) {
    if (limit.joint == joint) return limit;
  }
  throw std::invalid_argument("renderVelocityPlot: no limit for joint " + joint);
}

}  // namespace

bool renderVelocityPlot(const JointProgram& before, const RetimedProgram& retimed,
                        const std::vector<ProgramJointLimit>& limits, const std::string& png_path,
                        const std::string& title, VelocityPlotFiles* files, std::string* why,
                        const RobotModel* model) {
  const JointProgram& after = retimed.program;
  const std::size_t n = before.numJoints();
  if (after.joint_names != before.joint_names || after.numPoints() != before.numPoints() ||
      retimed.segment_factor.size() != before.numSegments()) {
    throw std::invalid_argument(
        "renderVelocityPlot: the retimed program does not hold the program's joints and points");
  }
  if (before.numPoints() < 2 || n == 0) {
    if (why) *why = "the program has fewer than 2 points or no joint: no velocity to plot";
    return false;
  }
  // The data: index 2j the joint's steps before retiming, 2j + 1 after, 2n the retimed segments
  // (their recording times), written only when there are some; all over the recording's time.
  const std::vector<double> x = pathTimes(before);
  std::ostringstream data;
  std::vector<double> y_max(n);
  for (std::size_t j = 0; j < n; ++j) {
    data << (j ? "\n\n" : "") << "# " << before.joint_names[j]
         << " before retiming: recording_time_s v\n";
    const double max_before = writeSteps(data, before, j, x);
    data << "\n\n# " << before.joint_names[j] << " after retiming: recording_time_s v\n";
    const double max_after = writeSteps(data, after, j, x);
    y_max[j] =
        std::max({max_before, max_after, limitOf(limits, before.joint_names[j]).max_velocity});
  }
  bool any_retimed = false;
  for (std::size_t k = 0; k < after.numSegments(); ++k) {
    if (retimed.segment_factor[k] <= 1.0) continue;
    if (!any_retimed) {
      data << "\n\n# retimed segments: recording_time_start_s recording_time_end_s factor\n";
    }
    any_retimed = true;
    data << shortestText(x[k]) << ' ' << shortestText(x[k + 1]) << ' '
         << shortestText(retimed.segment_factor[k]) << '\n';
  }
  const double x_end = x.back();
  const auto ms = [](double t_s) {  // the durations to the ms: a title, not the record
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(3);
    o << t_s << " s";
    return o.str();
  };
  const std::string full_title = title + " (program duration " + ms(retimed.duration_before_s) +
                                 " -> " + ms(retimed.duration_after_s) + " retimed)";

  // The script after its terminal and output lines, reading the data from `source`.
  auto body = [&](const std::string& source) {
    std::ostringstream gp;
    gp << "set multiplot layout " << n << ",1 title '" << gnuplotQuoted(full_title)
       << "' noenhanced\n"
       << "set grid\nset lmargin 12\nset rmargin 30\nset xrange [0:" << shortestText(x_end)
       << "]\nset style fill transparent solid 0.25 noborder\n";
    for (std::size_t j = 0; j < n; ++j) {
      const double limit = limitOf(limits, before.joint_names[j]).max_velocity;
      const double y = y_max[j] * (1.0 + 2.0 * kPlotRangePadding);
      gp << "set yrange [" << shortestText(-y) << ":" << shortestText(y) << "]\n"
         << "set ylabel '" << gnuplotQuoted(before.joint_names[j]) << " ("
         << velocityUnitOf(model, before.joint_names[j]) << ")' noenhanced\n"
         << "set xlabel '"
         << (j + 1 == n ? "recording time of the path (s), from its first waypoint" : "") << "'\n"
         << (j == 0 ? "set key outside right top box\n" : "set key off\n") << "plot ";
      if (any_retimed) {
        gp << source << " index " << 2 * n << " using (($1+$2)/2):(0):(($2-$1)/2):("
           << shortestText(y) << ") with boxxyerror lc rgb '#ff7f0e' title 'retimed segments', ";
      }
      gp << source << " index " << 2 * j
         << " using 1:2 with steps lw 1.5 lc rgb '#7f7f7f' title 'before retiming', " << source
         << " index " << 2 * j + 1
         << " using 1:2 with steps lw 2 lc rgb '#1f77b4' title 'after retiming', "
         << shortestText(limit) << " with lines dt 2 lw 1.5 lc rgb 'black' title '+-max velocity', "
         << shortestText(-limit) << " with lines dt 2 lw 1.5 lc rgb 'black' notitle\n";
    }
    gp << "unset multiplot\n";
    return gp.str();
  };
  const std::string terminal =
      "set terminal pngcairo size " + std::to_string(kWidth_px) + "," +
      std::to_string(kPanelHeight_px * static_cast<int>(n) + kTitleHeight_px) + " font ',9'\n";
  const std::string data_path = png_path + ".dat";
  std::string png;
  // Rendered from an inline copy of the data (nothing is written at the paths), to stdout.
  if (!runGnuplotCapturing(terminal + "$data << EOD\n" + data.str() + "EOD\n" + body("$data"), &png,
                           why)) {
    return false;
  }
  files->png = std::move(png);
  files->script = terminal + "set output '" + gnuplotQuoted(png_path) + "'\n" +
                  body("'" + gnuplotQuoted(data_path) + "'");
  files->data = data.str();
  return true;
}

}  // namespace haptictwin
