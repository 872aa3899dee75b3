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
#include "batch_outputs.hpp"
#include "failed_steps.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/gnuplot_plots.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_csv.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/util/step_count.hpp"
#include "option_tables.hpp"
#include "run_options.hpp"
#include "view_options.hpp"

namespace po = boost::program_options;
using namespace haptictwin;

namespace {

int run(int argc, char** argv) {
  app::RunOptions r;
  const app::TwinOptions& t = r.twin;
  const app::ModelOptions& m = t.model;
  const TwinParameters& params = t.params;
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

  app::checkSessionDuration(r.duration_s);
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
  script.release_time_s = r.release.resolve(r.duration_s);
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
  const std::string summary_path = r.summary.empty() ? app::stemOf(r.output) + ".json" : r.summary;
  std::vector<std::string> outputs = {r.output, summary_path};
  if (!r.wrench_log.empty()) outputs.push_back(r.wrench_log);
  app::InputIndex inputs;  // the files the session reads, also under another name
  if (!m.urdf.empty()) inputs.add(m.urdf, "URDF", "--urdf");
  if (vm.count("config")) inputs.add(vm["config"].as<std::string>(), "config file", "--config");
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (const std::string& gone : removeDeadPartials(outputs[i])) {
      std::cerr << "haptictwin-run: removed " << gone
                << ", left by a process that is no longer running\n";
    }
    checkOutputTarget(outputs[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (app::normalisedOutputPath(outputs[i]) == app::normalisedOutputPath(outputs[j])) {
        throw std::invalid_argument(shownPath(outputs[i]) + " and " + shownPath(outputs[j]) +
                                    " are the same file: -o, --summary and --wrench-log need "
                                    "different paths");
      }
    }
    if (const app::InputIndex::Input* in = inputs.find(outputs[i])) {
      throw std::invalid_argument(shownPath(outputs[i]) + " is the " + in->role + " (" + in->where +
                                  " " + shownPath(in->path) +
                                  "): writing it would destroy that input; choose another output");
    }
  }
  // Staged (created and held open) now, not when the session ends: an fd shortage during the
  // session (e.g. clients of the browser view) cannot lose it.
  StagedFile csv_file(r.output), summary_file(summary_path);
  std::unique_ptr<StagedFile> wrench_file;
  if (!r.wrench_log.empty()) wrench_file = std::make_unique<StagedFile>(r.wrench_log);

  app::BuiltTwin built = app::makeTwin(t, r.dt_s, "--dt");
  const app::LoadedModel& loaded = built.loaded;
  Twin& twin = built.twin;

  const std::string bound = "--duration " + app::formatDefault(r.duration_s) + " s at --dt " +
                            app::formatDefault(r.dt_s) + " s, --record-every " +
                            std::to_string(r.record_every);
  std::unique_ptr<TrajectoryRecorder> recorder_storage;
  try {
    recorder_storage = std::make_unique<TrajectoryRecorder>(
        *loaded.model, steps / static_cast<std::size_t>(r.record_every) + 2);
    if (!r.wrench_log.empty()) {
      checkRecordingSize(steps, sizeof(TimedRow) / sizeof(double), "the wrench log");
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(bound + ": " + e.what() +
                                " (a larger --record-every records less)");
  }
  TrajectoryRecorder& recorder = *recorder_storage;
  recorder.record(twin, Vector6d::Zero());  // the initial state, t = 0
  SessionSummary summary(twin);
  app::FailedStepWatch failures(twin);

  std::cerr << "haptictwin-run: " << loaded.model->getRobotName() << ", engine "
            << twin.getEngine().getName() << ", " << steps << " steps of " << r.dt_s
            << " s, profile " << toString(script.kind) << "\n";
  std::vector<TimedRow> wrench_rows;
  if (!r.wrench_log.empty()) wrench_rows.reserve(steps);
  // With a view open the session plays in real time, and the viewer thread's allocations would
  // spoil the per-step count: it is then not reported.
  std::unique_ptr<TwinViewer> viewer = app::openViewer(
      m, loaded.model, view, "haptictwin-run: " + loaded.model->getRobotName(), std::cerr);
  ViewState frame;
  const std::uint64_t alloc_before = getAllocationCount();
  std::uint64_t sampling_allocations = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * r.dt_s;
    const Vector6d wrench_F_H = script.calcWrench_F_H(t);
    if (!r.wrench_log.empty()) {
      TimedRow row;
      row.time_s = t;
      for (int i = 0; i < 6; ++i) row.values[static_cast<size_t>(i)] = wrench_F_H[i];
      wrench_rows.push_back(row);  // reserved: no allocation
    }
    twin.step(r.dt_s, wrench_F_H);
    failures.afterStep(t);
    summary.add(twin);
    // Sampling the felt mass allocates; it is not part of the step the per-step count is about.
    const std::uint64_t before_sample = getAllocationCount();
    summary.sampleFeltMass(twin);
    sampling_allocations += getAllocationCount() - before_sample;
    if ((k + 1) % static_cast<std::size_t>(r.record_every) == 0) {
      recorder.record(twin, wrench_F_H);
    }
    if (viewer) {
      fillViewState(twin, "simulation", frame);
      viewer->publish(frame);
      app::paceTo(start, static_cast<double>(k + 1) * r.dt_s);
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.setWallTime(wall);
  if (!viewer) {
    summary.setAllocations(getAllocationCount() - alloc_before - sampling_allocations);
  }

  failures.check("the session", steps);  // nothing is published

  writeTrajectoryCsv(csv_file.stream(), recorder);
  summary.printJson(summary_file.stream());
  std::vector<StagedFile*> data = {&csv_file};
  if (wrench_file) {
    writeWrenchLogCsv(wrench_file->stream(), wrench_rows);
    data.push_back(wrench_file.get());
  }
  publishWithMarkerLast(data, summary_file);

  summary.printText(std::cout);
  std::cout << "wrote      " << r.output << " (" << recorder.getNumRows() << " rows), "
            << summary_path << (r.wrench_log.empty() ? "" : ", " + r.wrench_log) << "\n";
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
