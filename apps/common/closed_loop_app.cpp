#include "closed_loop_app.hpp"
#include "contact_options.hpp"
#include "failed_steps.hpp"
#include "session_loop.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/sim/closed_loop.hpp"
#include "haptictwin/util/step_count.hpp"
#include "option_tables_session.hpp"

namespace po = boost::program_options;

namespace haptictwin::app {
namespace {

std::string formatLimit(double v, const char* unit) {
  if (std::isinf(v)) return "inf";
  std::ostringstream s;
  s << v << " " << unit;
  return s.str();
}

// The hand's moment limits pair with its force limits, one per force or one for all. The forces
// decide the sessions and replace the moments of every lower layer (the built-in scenario under
// a --max-hand-force typed on the command line): those become their default (one value, inf),
// whatever their count, so a new force list never pairs with moments chosen for another. What
// still does not pair is refused saying what to give.
void pairHandLimits(ClosedLoopScenario& s, const OptionOrigins& origins) {
  const auto origin = [&](const char* key) {
    const auto it = origins.find(key);
    return it == origins.end() ? OptionOrigin{std::numeric_limits<int>::max(), "the default"}
                               : it->second;
  };
  const OptionOrigin forces = origin("max-hand-force"), moments = origin("max-hand-moment");
  if (moments.layer > forces.layer) s.max_moments = ClosedLoopScenario().max_moments;
  if (s.max_moments.size() == 1) s.max_moments.assign(s.max_forces.size(), s.max_moments.front());
  if (s.max_moments.size() != s.max_forces.size()) {
    const auto from = [](const OptionOrigin& o) {
      return o.layer == 0 ? std::string("the command line") : o.where;
    };
    throw CommandLineError(
        "--max-hand-moment: " + std::to_string(s.max_moments.size()) + " values (from " +
        from(moments) + ") for " + std::to_string(s.max_forces.size()) +
        " force limits (--max-hand-force, from " + from(forces) + "): give " +
        (s.max_forces.size() == 1
             ? std::string("1 moment limit")
             : std::to_string(s.max_forces.size()) + " moment limits, one per force limit, or 1 "
                                                     "for all"));
  }
}

}  // namespace

const OptionTable<ClosedLoopScenario>& scenarioHandTable() {
  using C = ClosedLoopScenario;
  static const OptionTable<C> table = {
      releaseEntry<C>(HT_MEMBER(C, release), "time the hand lets go of the handle"),
      limitListEntry<C>("max-hand-force", HT_MEMBER(C, max_forces), "N",
                        "force limit F_max of the hand, or a list for one session each: "
                        "10,20,40,inf"),
      limitListEntry<C>("max-hand-moment", HT_MEMBER(C, max_moments), "N m",
                        "moment limit M_max, one per F_max (or a single value for all)"),
  };
  return table;
}

const OptionTable<ClosedLoopScenario>& scenarioSessionTable() {
  using C = ClosedLoopScenario;
  static const OptionTable<C> table = {
      pathOrNameEntry<C>("name", HT_MEMBER(C, name), "name of the output files"),
      pathOrNameEntry<C>("output-dir", HT_MEMBER(C, output_dir),
                         "directory for the CSV, JSON and PNG files (created if missing)"),
      sessionDurationEntry<C>(HT_MEMBER(C, duration_s), "simulated duration of each session (> 0)"),
      dtEntry<C>(HT_MEMBER(C, dt_s)),
      boolEntry<C>("plots", HT_MEMBER(C, plots), "draw PNG plots with gnuplot"),
  };
  return table;
}

po::options_description describeScenario(ClosedLoopScenario& s) {
  po::options_description all;
  po::options_description session("Session");
  addOptions(session, scenarioSessionTable(), s);
  po::options_description model("Robot model");
  po::options_description twin("Twin parameters and placement");
  addTwinOptions(model, twin, s.twin);
  po::options_description robot("Simulated haptic robot");
  addOptions(robot, hapticRobotTable(), s.robot);
  po::options_description hand("Simulated operator (hand-arm spring-damper)");
  static const OptionTable<OperatorParameters> hand_table =
      without(operatorTable(), {"max-hand-force", "max-hand-moment"});  // lists here
  addOptions(hand, hand_table, s.hand);
  addOptions(hand, scenarioHandTable(), s);
  addOptions(hand, handMotionTable(), s.motion);
  po::options_description views("Views (docs/visual.md)");
  addViewOptions(views, s.view);
  all.add(session).add(model).add(twin).add(robot).add(hand).add(views);
  return all;
}

bool parseScenario(int argc, const char* const* argv, const std::string& config_text,
                   ClosedLoopScenario& s, std::ostream& out, const std::string& usage,
                   const std::string& config_source) {
  po::options_description desc = describeScenario(s);
  po::variables_map vm;
  OptionOrigins origins;
  if (!parseAppOptions(argc, argv, desc,
                       "INI-style config file (key = value, as the long options); overrides the "
                       "app's built-in scenario, the command line overrides both",
                       usage, "\nThe app's built-in scenario (a config file):\n" + config_text,
                       config_text, vm, out, &origins, config_source)) {
    return false;
  }
  markGivenContactOptions(vm, s.twin.contact);
  checkOptions([&] {
    checkControlPeriod(s.dt_s, s.twin.params.max_dt_s, "--dt");
    countSteps(s.duration_s, s.dt_s, "--duration");  // refused here, before any session
    pairHandLimits(s, origins);
  });
  return true;
}

SessionFiles stageSessionFiles(const ClosedLoopScenario& s, const std::string& label) {
  std::filesystem::create_directories(s.output_dir);
  const std::string stem = s.output_dir + "/" + s.name + (label.empty() ? "" : "_" + label);
  SessionFiles files;
  files.csv_path = stem + ".csv";
  files.json_path = stem + ".json";
  files.csv = std::make_unique<StagedFile>(files.csv_path);
  files.json = std::make_unique<StagedFile>(files.json_path);
  return files;
}

SessionResult runSession(const ClosedLoopScenario& s, double max_force_N, double max_moment_Nm,
                         const std::string& label, SessionFiles* files, TwinViewer* viewer) {
  const bool write_files = files != nullptr;
  BuiltTwin built = makeTwin(s.twin, s.dt_s, "--dt");
  const LoadedModel& loaded = built.loaded;
  Twin& twin = built.twin;
  SimulatedHapticRobot robot(s.robot, s.dt_s, twin.getX_HF_setpoint());
  OperatorParameters hand_params = s.hand;
  hand_params.max_force_N = max_force_N;
  hand_params.max_moment_Nm = max_moment_Nm;
  hand_params.release_time_s = s.release.resolve(s.duration_s);
  const SimulatedOperator hand(hand_params, makeHandTarget(s.motion, twin.getX_HF_setpoint()));
  ClosedLoop loop(twin, robot, hand, s.dt_s);

  const std::size_t steps = countSteps(s.duration_s, s.dt_s, "--duration");
  const RobotModel& model = *loaded.model;
  const int n = model.getNumJoints();
  // The whole session is held in memory (the plots need it): bounded by kMaxRecordingBytes.
  std::unique_ptr<TrajectoryRecorder> recorder_storage;
  try {
    checkRecordingSize(steps, 2, "the tracking errors");
    recorder_storage = std::make_unique<TrajectoryRecorder>(model, write_files ? steps + 1 : 1,
                                                            true, built.contact != nullptr);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--duration " + shortestText(s.duration_s) + " s at --dt " +
                                shortestText(s.dt_s) + " s: " + e.what());
  }
  TrajectoryRecorder& recorder = *recorder_storage;
  SessionResult r;
  if (write_files) {
    r.csv_path = files->csv_path;
    r.json_path = files->json_path;
  }
  recorder.record(twin, Vector6d::Zero(), &robot.getX_HF());
  SessionSummary summary(twin);
  if (built.contact) summary.setContact(*built.contact);
  FailedStepWatch failures(twin);
  r.label = label;
  r.errors.label = label;
  r.errors.translation_m.reserve(steps);
  r.errors.rotation_rad.reserve(steps);
  const Eigen::Vector3d p_start = twin.getX_RE().translation();
  SessionLoopOptions loop_options;
  loop_options.viewer = viewer;
  SessionLoop session(twin, summary, failures, loop_options);
  session.run(
      steps, s.dt_s,
      [&](std::size_t) {
        const double t = twin.getTime();
        loop.step();
        return t;
      },
      [&](std::size_t) {
        if (write_files) recorder.record(twin, loop.getMeasuredWrench(), &robot.getX_HF());
        r.errors.translation_m.push_back(loop.getTranslationError());
        r.errors.rotation_rad.push_back(loop.getRotationError());
        for (int i = 0; i < n; ++i) {
          const Joint& j = model.getJoint(i);
          r.max_speed = std::max(r.max_speed, std::abs(twin.getQd()[i]));
          if (j.hasPositionLimits()) {
            r.max_limit_violation = std::max(
                {r.max_limit_violation, twin.getQ()[i] - j.upper, j.lower - twin.getQ()[i]});
          }
        }
      });
  r.wall_time_s = session.getWallTime_s();
  r.steps = summary.getNumSteps();
  r.refused_steps = summary.getNumRefusedSteps();
  for (const JointStats& js : summary.getJointStats()) {
    r.steps_at_lower.push_back(js.steps_at_lower);
    r.steps_at_upper.push_back(js.steps_at_upper);
  }
  r.final_twin_speed = twin.getQd().norm();
  r.end_effector_travel_m = (twin.getX_RE().translation() - p_start).norm();
  std::ostringstream text;
  summary.printText(text);
  r.summary_text = text.str();

  failures.check("session " + (label.empty() ? s.name : label), steps);  // nothing published
  if (write_files) {
    writeTrajectoryCsv(files->csv->stream(), recorder);
    summary.printJson(files->json->stream());
    publishWithMarkerLast({files->csv.get()}, *files->json);
    if (s.plots) {
      r.plot_path = stemOf(r.csv_path) + "_joints.png";
      std::string why;
      const std::string title = model.getRobotName() + ": joint trajectories" +
                                (label.empty() ? "" : " (" + label + ")") +
                                ", limits dashed, at a limit in red";
      if (!plotJointTrajectories(r.csv_path, r.plot_path, model, title, &why)) {
        std::cerr << "warning: no joint plot: " << why << "\n";
        r.plot_path.clear();
      }
    }
  }
  return r;
}

int runClosedLoopApp(int argc, char** argv, const std::string& app_name,
                     const std::string& description, const std::string& default_config,
                     const std::string& default_config_source) {
  try {
    ClosedLoopScenario s;
    if (!parseScenario(argc, argv, default_config, s, std::cout,
                       "Usage: " + app_name + " [options]\n" + description,
                       default_config_source)) {
      return 0;
    }
    const std::vector<double>& forces = s.max_forces;
    const std::vector<double>& moments = s.max_moments;
    std::vector<TrackingErrorSeries> series;
    std::cout << std::setprecision(4);
    // Every session's outputs are staged before the first session and before the views open
    // (docs/limits.md): a bad path costs no session, and no session's files wait on a
    // descriptor that the browser view's clients could hold by then.
    std::vector<std::string> labels;
    std::vector<SessionFiles> files;
    for (const double f : forces) {
      labels.push_back(
          forces.size() == 1 ? "" : "F" + (std::isinf(f) ? std::string("inf") : shortestText(f)));
      files.push_back(stageSessionFiles(s, labels.back()));
    }
    std::unique_ptr<TwinViewer> viewer;
    if (s.view.any()) {
      // Each session builds its own twin; the view draws the scene they share.
      const std::optional<Scene> scene =
          s.twin.contact.scene.empty() ? std::nullopt
                                       : std::optional<Scene>(loadContactScene(s.twin.contact));
      viewer = openViewer(s.twin.model, loadModel(s.twin.model).model, s.view, app_name, std::cerr,
                          scene ? &*scene : nullptr);
    }
    for (size_t k = 0; k < forces.size(); ++k) {
      const std::string& label = labels[k];
      std::cerr << app_name << ": session " << (k + 1) << "/" << forces.size() << ", F_max "
                << formatLimit(forces[k], "N") << ", M_max " << formatLimit(moments[k], "N m")
                << ", " << s.duration_s << " s\n";
      SessionResult r = runSession(s, forces[k], moments[k], label, &files[k], viewer.get());
      std::vector<double> ep = r.errors.translation_m, er = r.errors.rotation_rad;
      std::sort(ep.begin(), ep.end());
      std::sort(er.begin(), er.end());
      auto pct = [](const std::vector<double>& v, double p) {
        return v.empty() ? 0.0 : v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
      };
      std::cout << r.summary_text;
      std::cout << "tracking   translation median " << pct(ep, 0.5) * 1e3 << " mm, p95 "
                << pct(ep, 0.95) * 1e3 << " mm, max " << ep.back() * 1e3 << " mm; rotation median "
                << pct(er, 0.5) * 180 / M_PI << " deg, p95 " << pct(er, 0.95) * 180 / M_PI
                << " deg, max " << er.back() * 180 / M_PI << " deg\n";
      std::cout << "wrote      " << r.csv_path << ", " << r.json_path
                << (r.plot_path.empty() ? "" : ", " + r.plot_path) << "\n\n";
      r.errors.label =
          "F_max " + formatLimit(forces[k], "N") + ", M_max " + formatLimit(moments[k], "N m");
      series.push_back(std::move(r.errors));
    }
    if (s.plots) {
      const std::string png = s.output_dir + "/" + s.name + "_tracking.png";
      std::string why;
      if (plotTrackingErrors(series, png,
                             "tracking error between the haptic robot's setpoint and its pose",
                             &why)) {
        std::cout << "wrote      " << png << "\n";
      } else {
        std::cerr << "warning: no tracking plot: " << why << "\n";
      }
    }
    if (viewer) {
      std::this_thread::sleep_for(std::chrono::duration<double>(s.view.hold_s));
      viewer->stop();
      printWebViewCounters(*viewer, std::cout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << app_name << ": " << describeFailure(e) << "\n";
  }
  return 2;
}

}  // namespace haptictwin::app
