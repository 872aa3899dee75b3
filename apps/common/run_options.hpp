// haptictwin-run's options: the session (duration, dt, the scripted operator wrench, outputs),
// the model and twin (twinOptionTable) and the views, as --help and config files show them, and
// what the session is built from them (the script, the step count), refused before any output.
#pragma once

#include <boost/program_options.hpp>
#include <cstddef>
#include <string>

#include "app_options.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "option_tables.hpp"
#include "view_options.hpp"

namespace haptictwin::app {

struct RunOptions {
  double duration_s = 10.0;  ///< simulated (s)
  double dt_s = 1e-3;        ///< control period (s)
  std::string profile = "tour";
  double force_amplitude_N = 25.0;
  double moment_amplitude_Nm = 2.0;
  std::string push = "0,0,0,0,0,0";                    ///< fx,fy,fz (N), mx,my,mz (N m)
  ReleaseTime release = ReleaseTime::atFraction(0.8);  ///< the operator lets go
  std::string output = "haptictwin-run.csv";
  std::string summary;
  unsigned record_every = 1;
  bool plot = true;
  std::string wrench_log;
  TwinOptions twin;
  ViewOptions view;
};

/// --duration ... --plot, --release: haptictwin-run's session options.
const OptionTable<RunOptions>& runSessionTable();

/// Every option of haptictwin-run, writing into `r` (which must outlive the parse).
boost::program_options::options_description describeRun(RunOptions& r);

/// The scripted operator wrench of `r` (--profile, the amplitudes, --push, --release resolved
/// in --duration, which must be > 0). Throws std::invalid_argument naming the option.
ScriptedWrench makeScript(const RunOptions& r);

/// The number of twin steps of the session (--duration at --dt, --dt within the twin's stable
/// step), and with a --wrench-log at most kMaxTimedCsvRows (what haptictwin-batch replays).
/// Throws std::invalid_argument / ParameterError naming the option.
std::size_t countRunSteps(const RunOptions& r);

}  // namespace haptictwin::app
