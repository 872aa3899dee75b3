// haptictwin-run: the main job. Runs the twin of a robot (built-in Panda by default) under a
// scripted operator wrench for a given duration and writes the trajectory CSV
// (docs/csv-schema.md), a JSON summary, and a summary on stdout.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <thread>

#include "app_options.hpp"
#include "failed_steps.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/gnuplot_plots.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/util/step_count.hpp"
#include "run_outputs.hpp"
#include "scripted_session.hpp"
#include "session_loop.hpp"
#include "view_options.hpp"

namespace po = boost::program_options;
using namespace haptictwin;

namespace {

struct RunOptions {
  double duration_s = 10.0;
  double dt_s = 1e-3;
  std::string profile = "tour";
  double force_amplitude_N = 25.0;
  double moment_amplitude_Nm = 2.0;
  std::string push = "0,0,0,0,0,0";
  double release_s = -1.0;
  std::string output = "haptictwin-run.csv";
  std::string summary;
  unsigned record_every = 1;
  bool plot = true;
  std::string wrench_log;
};

int run(int argc, char** argv) {
  RunOptions r;
  app::ModelOptions m;
  app::ViewOptions view;
  TwinParameters params;
  std::string X_HR_text, X_EF_text, engine_name;

  po::options_description session("Session");
  session.add_options()("duration", app::withDefault(r.duration_s), "simulated duration (s)")(
      "dt", app::withDefault(r.dt_s), "control period, one twin step (s)")(
      "profile", po::value(&r.profile)->default_value(r.profile),
      "scripted operator wrench: tour (sinusoids), push (constant --push), zero")(
      "force-amplitude", app::withRange(r.force_amplitude_N, "force-amplitude"),
      "tour: amplitude of each force component (N)")(
      "moment-amplitude", app::withRange(r.moment_amplitude_Nm, "moment-amplitude"),
      "tour: amplitude of each moment component (N m)")(
      "push", po::value(&r.push)->default_value(r.push),
      "push: constant wrench at F in H, fx,fy,fz (N),mx,my,mz (N m)")(
      "release", app::withDefault(r.release_s),
      "time at which the operator lets go (s); negative: at 80 % of the duration")(
      "output,o", po::value(&r.output)->default_value(r.output),
      "trajectory CSV to write (docs/csv-schema.md)")(
      "summary", po::value(&r.summary),
      "JSON summary to write (default: the output path with .json)")(
      "record-every", app::countOption(r.record_every, "record-every", 1, kMaxSteps),
      "record every N-th step (1: all)")(
      "wrench-log", po::value(&r.wrench_log),
      "also write the wrench applied in each step as a wrench log (time_s and f_F_H/m_F_H), "
      "which haptictwin-batch replays bit-exactly")(
      "plot", po::value(&r.plot)->default_value(r.plot),
      "draw the joint trajectories with their limits as <output>.png (needs gnuplot)");
  po::options_description model("Robot model");
  app::addModelOptions(model, m);
  po::options_description twin_opts("Twin parameters and placement");
  app::addTwinOptions(twin_opts, params, X_HR_text, X_EF_text, engine_name);
  po::options_description views("Views (docs/visual.md)");
  app::addViewOptions(views, view);
  po::options_description all;
  all.add(session).add(model).add(twin_opts).add(views);

  po::variables_map vm;
  if (!app::parseAppOptions(argc, argv, all,
                            "INI-style config file with any of the long options below (key = "
                            "value); the command line wins",
                            "Usage: haptictwin-run [options]\nRuns the haptic twin of a robot "
                            "under a scripted operator wrench and writes its trajectory.\n",
                            "", "", vm, std::cout)) {
    return 0;
  }

  app::checkSessionDuration(r.duration_s);
  if (std::isnan(r.release_s)) {
    throw std::invalid_argument(
        "--release: nan is not a time (s; negative: at 80 % of the duration)");
  }
  ScriptedWrench script;  // its options are refused here, before any output is staged
  try {
    script.kind = parseWrenchProfileKind(r.profile);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--profile: ") + e.what());
  }
  script.force_amplitude_N = r.force_amplitude_N;
  script.moment_amplitude_Nm = r.moment_amplitude_Nm;
  const std::vector<double> push = app::parseNumbers("push", r.push, 6);
  for (const double v : push) app::checkOptionValue("push", v);
  script.push = Eigen::Map<const Vector6d>(push.data());
  script.release_time_s = r.release_s >= 0.0 ? r.release_s : 0.8 * r.duration_s;
  checkControlPeriod(r.dt_s, params.max_dt_s, "--dt");
  const std::size_t steps = countSteps(r.duration_s, r.dt_s, "--duration");
  if (!r.wrench_log.empty() && steps > kMaxTimedCsvRows) {
    // One bound: a wrench log is written only if haptictwin-batch can replay it.
    throw std::invalid_argument(
        "--wrench-log: --duration " + app::formatDefault(r.duration_s) + " s at --dt " +
        app::formatDefault(r.dt_s) + " s is " + std::to_string(steps) + " rows, more than the " +
        std::to_string(kMaxTimedCsvRows) +
        " data rows a wrench log may have (kMaxTimedCsvRows, what haptictwin-batch reads): "
        "shorten --duration or record the session in parts");
  }

  // Every output is checked and staged before the session, so a bad path fails at once; they
  // are published only when the session is complete and right.
  const app::RunOutputPaths paths = {
      r.output, r.summary.empty() ? app::stemOf(r.output) + ".json" : r.summary, r.wrench_log};
  app::InputIndex inputs;  // the files the session reads, also under another name
  if (!m.urdf.empty()) inputs.add(m.urdf, "URDF", "--urdf");
  if (vm.count("config")) inputs.add(vm["config"].as<std::string>(), "config file", "--config");
  app::RunOutputs files = app::stageRunOutputs(paths, inputs, std::cerr);

  const app::LoadedModel loaded = app::loadModel(m);
  Twin twin = app::makeTwin(loaded, params, X_HR_text, X_EF_text, engine_name, r.dt_s, "--dt");
  const app::ScriptedSessionSettings settings = {r.duration_s, r.dt_s, steps, r.record_every,
                                                 !r.wrench_log.empty()};
  app::ScriptedSessionRecording recording =
      app::makeScriptedSessionRecording(*loaded.model, settings);
  SessionSummary summary(twin);
  app::FailedStepWatch failures(twin);

  std::cerr << "haptictwin-run: " << loaded.model->getRobotName() << ", engine "
            << twin.getEngine().getName() << ", " << steps << " steps of " << r.dt_s
            << " s, profile " << toString(script.kind) << "\n";
  // With a view open the session plays in real time, and the viewer thread's allocations would
  // spoil the per-step count: it is then not reported.
  std::unique_ptr<TwinViewer> viewer = app::openViewer(
      m, loaded.model, view, "haptictwin-run: " + loaded.model->getRobotName(), std::cerr);
  app::SessionLoopOptions loop_options;
  loop_options.viewer = viewer.get();
  loop_options.count_allocations = &getAllocationCount;
  app::SessionLoop loop(twin, summary, failures, loop_options);
  app::runScriptedSession(twin, script, settings, loop, recording);
  if (!viewer) summary.setAllocations(loop.getStepAllocations());

  failures.check("the session", steps);  // nothing is published
  app::publishRunOutputs(files, *recording.trajectory, summary, recording.wrench_log);

  summary.printText(std::cout);
  std::cout << "wrote      " << r.output << " (" << recording.trajectory->getNumRows() << " rows), "
            << paths.summary << (r.wrench_log.empty() ? "" : ", " + r.wrench_log) << "\n";
  if (r.plot) {
    const std::string png = app::stemOf(r.output) + ".png";
    std::string why;
    if (plotJointTrajectories(r.output, png, *loaded.model,
                              loaded.model->getRobotName() + ": joint trajectories (" +
                                  toString(script.kind) + " profile), limits dashed",
                              &why)) {
      std::cout << "wrote      " << png << "\n";
    } else {
      std::cerr << "haptictwin-run: warning: no plot: " << why << "\n";
    }
  }
  if (viewer) {
    // The files are written: the views stay open on the final state for --hold seconds.
    std::this_thread::sleep_for(std::chrono::duration<double>(view.hold_s));
    viewer->stop();
    app::printWebViewCounters(*viewer, std::cout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const po::error& e) {
    std::cerr << "haptictwin-run: " << e.what() << " (see --help)\n";
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-run: " << e.what() << "\n";
  }
  return 2;
}
