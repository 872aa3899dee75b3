#include "program_app.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <optional>
#include <sstream>

#include "haptictwin/io/json.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/program/joint_samples.hpp"
#include "haptictwin/program/joint_trajectory_yaml.hpp"
#include "haptictwin/program/program_csv.hpp"
#include "haptictwin/program/velocity_plot.hpp"
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"
#include "haptictwin/util/sha256.hpp"
#include "program_options.hpp"
#include "program_outputs.hpp"
#include "program_sidecar.hpp"
#include "session_model.hpp"

namespace haptictwin::app {

namespace {

/// Linux's MAX_ARG_STRLEN: the most bytes of one command-line argument (with its NUL).
constexpr std::size_t kMaxArgBytes = 128 * 1024;

std::string unitOf(const RobotModel& model, const std::string& joint) {
  const std::optional<int> i = model.findJointIndex(joint);
  return i ? positionUnit(model.getJoint(*i).type) : "rad";
}

std::string where(const ProgramRecord& r, const LimitExcess& e) {
  return shortestText(e.worst_source_time_s) + " s (" + shownPath(r.input) + ":" +
         std::to_string(e.worst_source_line) + ")";
}

void printExcess(std::ostream& out, const ProgramRecord& r, const char* what, const char* items,
                 const LimitExcess& e, const std::string& unit) {
  out << "    " << std::left << std::setw(13) << what << std::right;
  if (e.count == 0) {
    out << "within (worst " << std::setprecision(4) << e.worst_ratio << " of the limit)\n";
    return;
  }
  out << e.count << " " << items << (e.count == 1 ? "" : "s") << " above, worst "
      << std::setprecision(4) << e.worst_ratio << " x the limit (" << e.worst_value << " " << unit
      << ") at " << where(r, e) << "\n";
}

// Every joint's margins, or (`brief`) one line when every limit is met.
void printCheck(std::ostream& out, const ProgramRecord& r, const RobotModel& model,
                const char* title, const std::vector<JointLimitCheck>& check, bool brief) {
  out << title << (withinLimits(check) ? ": within every limit\n" : ":\n");
  if (withinLimits(check) && brief) return;
  for (std::size_t j = 0; j < check.size(); ++j) {
    const std::string unit = unitOf(model, check[j].joint);
    out << "  " << check[j].joint << "\n";
    printExcess(out, r, "velocity", "segment", check[j].velocity, unit + "/s");
    if (r.limits[j].max_acceleration > 0.0) {
      printExcess(out, r, "acceleration", "point", check[j].acceleration, unit + "/s^2");
    }
  }
}

void printLimits(std::ostream& out, const RobotModel& model,
                 const std::vector<ProgramJointLimit>& limits) {
  out << "limits\n";
  for (const ProgramJointLimit& l : limits) {
    const std::string unit = unitOf(model, l.joint);
    out << "  " << std::left << std::setw(16) << l.joint << std::right << " max velocity "
        << std::setprecision(6) << l.max_velocity << " " << unit << "/s (" << l.velocity_source
        << "), max acceleration ";
    if (l.max_acceleration > 0.0) {
      out << l.max_acceleration << " " << unit << "/s^2 (" << l.acceleration_source << ")\n";
    } else {
      out << "none\n";
    }
  }
  for (const ProgramJointLimit& l : limits) {
    if (!l.note.empty()) out << "note       " << l.joint << ": " << l.note << "\n";
  }
}

// The model of the session: the options given, else its JSON's; `samples` must have its joints.
SessionModel chooseModel(const ProgramOptions& o) {
  if (o.model_given) return {o.model, o.model.urdf.empty() ? "--model" : "--urdf"};
  return modelFromSessionJson(o.input);
}

}  // namespace

int runProgramApp(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  ProgramOptions o;
  if (!parseProgramOptions(argc, argv, o, out)) return 0;
  const std::string stem = programOutputStem(o);
  const std::int64_t start_offset_ns = std::llround(o.start_time_s * 1e9);  // <= 3600 s: in range

  // Every output is checked before any work: an output that is an input, or not a regular file.
  std::vector<ProgramFile> files = programOutputFiles(stem, o.plot);
  const std::string sidecar_path = programSidecarPath(stem);
  const SessionModel chosen = chooseModel(o);
  InputIndex inputs;
  inputs.add(o.input, "session CSV", "the input");
  if (!o.model_given) inputs.add(sessionJsonPath(o.input), "session's JSON", "beside the input");
  if (!chosen.options.urdf.empty()) inputs.add(chosen.options.urdf, "URDF", chosen.origin);
  if (!o.joint_limits.empty()) inputs.add(o.joint_limits, "joint limits YAML", "--joint-limits");
  checkStemOutputs(files, sidecar_path, inputs, err, "haptictwin-program");

  ProgramRecord r;
  r.input = o.input;
  r.model_options = chosen.options;
  r.model_origin = chosen.origin;
  const LoadedModel loaded = loadModel(chosen.options);
  const RobotModel& model = *loaded.model;
  r.base = model.getBaseLink();
  r.tip = model.getTipLink();
  r.scale = model.getScale();
  JointSamples samples;
  try {
    samples = readJointSamples(o.input, model);
  } catch (const std::runtime_error& e) {
    // The hint only for the columns (the header, line 1): a NaN or a time is no model matter.
    const std::string header = shownPath(o.input) + ":1:";
    if (o.model_given || std::string(e.what()).find(header) == std::string::npos) throw;
    throw std::runtime_error(std::string(e.what()) + " (the model " + model.getRobotName() +
                             " is from " + chosen.origin +
                             "; give --model or --urdf if the "
                             "session is of another robot)");
  }
  r.input_sha256 = sha256HexOfFile(o.input);
  r.rows = samples.numRows();

  ProgramLimitOptions limit_options;
  limit_options.joint_limits_yaml = o.joint_limits;
  if (o.max_velocity > 0.0) limit_options.max_velocity = o.max_velocity;
  limit_options.velocity_scale = r.velocity_scale = o.velocity_scale;
  limit_options.acceleration_scale = r.acceleration_scale = o.acceleration_scale;
  std::vector<std::string> ignored;
  r.limits = resolveProgramLimits(model, limit_options, &ignored);
  r.tolerance = o.tolerance;
  r.start_time_s = o.start_time_s;

  r.before = makeJointProgram(samples, o.tolerance);
  r.check_before = checkProgramLimits(r.before, r.limits);
  r.retimed = retimeProgram(r.before, r.limits);
  r.check_after = checkProgramLimits(r.retimed.program, r.limits);
  const JointProgram& program = r.retimed.program;

  for (ProgramFile& f : files) {
    if (f.role == "csv") f.bytes = toText([&](std::ostream& s) { writeProgramCsv(s, program); });
    if (f.role == "yaml") {
      f.bytes = toText(
          [&](std::ostream& s) { writeJointTrajectoryYaml(s, program, start_offset_ns, f.path); });
    }
    if (f.role == "goal_yaml") {
      f.bytes = toText([&](std::ostream& s) {
        writeFollowJointTrajectoryGoalYaml(s, program, start_offset_ns, f.path);
      });
    }
  }
  if (o.plot) {
    VelocityPlotFiles plot;
    std::string why;
    const std::string png_path = stem + ".png";
    if (renderVelocityPlot(r.before, r.retimed, r.limits, png_path,
                           model.getRobotName() + ": joint velocities before and after retiming, "
                                                  "limits dashed",
                           &plot, &why, &model)) {
      for (ProgramFile& f : files) {
        if (f.role == "png") f.bytes = plot.png;
        if (f.role == "png_gp") f.bytes = plot.script;
        if (f.role == "png_dat") f.bytes = plot.data;
      }
    } else {
      err << "haptictwin-program: warning: no plot: " << why << "\n";
      files.erase(std::remove_if(files.begin(), files.end(),
                                 [](const ProgramFile& f) { return f.role.rfind("png", 0) == 0; }),
                  files.end());
    }
  }
  const std::string sidecar =
      toText([&](std::ostream& s) { writeJson(s, programSidecarJson(r, files)); });
  publishStemOutputs(files, sidecar_path, sidecar);

  // The report.
  out << "source     " << shownPath(o.input) << " (" << r.rows << " rows, sha256 "
      << r.input_sha256.substr(0, 16) << "...)\n";
  out << "model      " << model.getRobotName() << " (" << model.getSource() << "), " << r.base
      << " -> " << r.tip << ", scale " << shortestText(r.scale) << ", from " << chosen.origin
      << "\n";
  printLimits(out, model, r.limits);
  for (const std::string& j : ignored) {
    out << "note       " << shownPath(o.joint_limits) << ": " << j
        << " is no joint of the chain: ignored\n";
  }
  out << "waypoints  " << r.before.numPoints() << " of " << r.rows << " rows (tolerance "
      << shortestText(o.tolerance) << " rad or m)\n";
  printCheck(out, r, model, "check before", r.check_before, false);
  out << "retimed    " << r.retimed.numRetimedSegments() << " of " << program.numSegments()
      << " segments (" << r.retimed.velocity_segments << " for velocity, "
      << r.retimed.acceleration_passes << " acceleration passes)\n";
  out << "duration   " << std::setprecision(9) << r.retimed.duration_before_s << " s before, "
      << r.retimed.duration_after_s << " s after; the first point at start time "
      << shortestText(o.start_time_s) << " s\n";
  printCheck(out, r, model, "check after", r.check_after, true);
  out << "wrote      ";
  for (const ProgramFile& f : files) out << f.path << ", ";
  out << sidecar_path << "\n";
  for (const ProgramFile& f : files) {
    if ((f.role == "yaml" || f.role == "goal_yaml") && f.bytes.size() > kMaxArgBytes) {
      out << "warning    " << f.path << " is " << f.bytes.size()
          << " bytes, above the 131072 (128 KiB) of one command-line argument on Linux "
             "(MAX_ARG_STRLEN): `ros2 "
          << (f.role == "yaml" ? "topic pub" : "action send_goal") << " ... \"$(cat " << f.path
          << ")\"` fails; deliver it with --ros2-publish instead\n";
    }
  }

  if (!o.ros2_publish) return 0;
  JointTrajectoryPublishConfig config;
  config.topic = o.ros2_topic;
  config.domain_id = o.ros2_domain;
  config.match_timeout_s = o.ros2_match_timeout_s;
  config.ack_timeout_s = o.ros2_ack_timeout_s;
  config.start_offset_ns = start_offset_ns;
  try {
    const JointTrajectoryPublishResult sent = publishJointTrajectory(program, config);
    out << "ros2       " << o.ros2_topic << " (DDS " << sent.dds_topic << ", " << sent.dds_type
        << "), domain " << sent.domain_id << ": " << sent.subscribers << " subscriber"
        << (sent.subscribers == 1 ? "" : "s") << ", "
        << (sent.acknowledged ? "acknowledged" : "NOT acknowledged")
        << (sent.reader_reliable ? ""
                                 : " (a best-effort reader: its acknowledgement proves nothing)")
        << "\n";
    if (!sent.acknowledged) {
      err << "haptictwin-program: the program was published but not acknowledged; the files "
             "are written\n";
      return kProgramDeliveryFailed;
    }
  } catch (const std::exception& e) {
    err << "haptictwin-program: delivery failed (the files are written): " << e.what() << "\n";
    return kProgramDeliveryFailed;
  }
  return 0;
}

}  // namespace haptictwin::app
