// haptictwin-run: the main job. Runs the twin of a robot (built-in Panda by default) under a
// scripted operator wrench for a given duration and writes the trajectory CSV
// (docs/csv-schema.md), a JSON summary, and a summary on stdout.
#include <boost/program_options.hpp>
#include <chrono>
#include <iostream>
#include <thread>

#include "app_options.hpp"
#include "failed_steps.hpp"
#include "haptictwin/io/gnuplot_plots.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "run_options.hpp"
#include "run_outputs.hpp"
#include "scripted_session.hpp"
#include "session_loop.hpp"
#include "view_options.hpp"

namespace po = boost::program_options;
using namespace haptictwin;

namespace {

int run(int argc, char** argv) {
  app::RunOptions r;
  const app::TwinOptions& t = r.twin;
  const app::ModelOptions& m = t.model;
  const app::ViewOptions& view = r.view;
  const po::options_description all = app::describeRun(r);

  po::variables_map vm;
  if (!app::parseAppOptions(argc, argv, all,
                            "INI-style config file with any of the long options below (key = "
                            "value); the command line wins",
                            "Usage: haptictwin-run [options]\nRuns the haptic twin of a robot "
                            "under a scripted operator wrench and writes its trajectory.\n",
                            "", "", vm, std::cout)) {
    return 0;
  }
  app::markGivenContactOptions(vm, r.twin.contact);

  // Refused here, before any output is staged.
  ScriptedWrench script;
  std::size_t steps = 0;
  app::checkOptions([&] {
    script = app::makeScript(r);
    steps = app::countRunSteps(r);
  });

  // The twin is built first: a model, --dt or --q0 it refuses leaves no directory behind.
  app::BuiltTwin built = app::makeTwin(t, r.dt_s, "--dt");
  const app::LoadedModel& loaded = built.loaded;
  Twin& twin = built.twin;

  // Every output is checked and staged before the session, so a bad path fails before any step;
  // they are published only when the session is complete and right.
  const app::RunOutputPaths paths = {
      r.output, r.summary.empty() ? app::stemOf(r.output) + ".json" : r.summary, r.wrench_log};
  app::InputIndex inputs;  // the files the session reads, also under another name
  if (!m.urdf.empty()) inputs.add(m.urdf, "URDF", "--urdf");
  if (!t.contact.scene.empty()) inputs.add(t.contact.scene, "scene", "--scene");
  if (vm.count("config")) inputs.add(vm["config"].as<std::string>(), "config file", "--config");
  app::RunOutputs files = app::stageRunOutputs(paths, inputs, std::cerr);

  const app::ScriptedSessionSettings settings = {
      r.duration_s, r.dt_s, steps, r.record_every, !r.wrench_log.empty(), built.contact != nullptr};
  app::ScriptedSessionRecording recording =
      app::makeScriptedSessionRecording(*loaded.model, settings);
  SessionSummary summary(twin);
  if (built.contact) summary.setContact(*built.contact);
  app::FailedStepWatch failures(twin);

  std::cerr << "haptictwin-run: " << loaded.model->getRobotName() << ", engine "
            << twin.getEngine().getName() << ", " << steps << " steps of " << r.dt_s
            << " s, profile " << toString(script.kind) << "\n";
  // The per-step allocation count is of this thread around each step: a view's threads
  // (desktop, --serve) allocate apart and are not counted.
  std::unique_ptr<TwinViewer> viewer =
      app::openViewer(m, loaded.model, view, "haptictwin-run: " + loaded.model->getRobotName(),
                      std::cerr, built.contact ? &built.contact->scene : nullptr);
  app::SessionLoopOptions loop_options;
  loop_options.viewer = viewer.get();
  app::SessionLoop loop(twin, summary, failures, loop_options);
  app::runScriptedSession(twin, script, settings, loop, recording);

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
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-run: " << app::describeFailure(e) << "\n";
  }
  return 2;
}
