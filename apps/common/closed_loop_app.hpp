// The shared runner of the per-robot closed-loop apps (apps/excavator, apps/scara, apps/panda):
// a twin, a simulated haptic robot and a simulated operator in the paper's Fig. 3 loop, with a
// scenario from an INI-style config (each app embeds its own defaults; --config and the command
// line override them). Writes the trajectory CSV (docs/csv-schema.md plus the haptic robot's
// actual pose), a JSON summary and PNG plots.
#pragma once

#include <boost/program_options.hpp>
#include <memory>
#include <string>
#include <vector>

#include "app_options.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/gnuplot_plots.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "option_tables.hpp"
#include "simulation_options.hpp"
#include "view_options.hpp"

namespace haptictwin::app {

struct ClosedLoopScenario {
  std::string name = "session";
  TwinOptions twin;
  HapticRobotParameters robot;
  OperatorParameters hand;  ///< its max_force_N and max_moment_Nm: from the lists below
  /// Force and moment limits of the hand, one session per force: --max-hand-force 10,20,40,inf
  /// (N); the moments (N m) one per force, or one for all.
  std::vector<double> max_forces = {std::numeric_limits<double>::infinity()},
                      max_moments = {std::numeric_limits<double>::infinity()};
  ReleaseTime release = ReleaseTime::never();  ///< resolved with duration_s
  HandMotionOptions motion;
  ViewOptions view;
  double duration_s = 20.0, dt_s = 1e-3;
  std::string output_dir = ".";
  bool plots = true;
};

/// The scenario's own options beside the shared tables: --release and the lists of
/// --max-hand-force and --max-hand-moment (each value read as operatorTable() reads one).
const OptionTable<ClosedLoopScenario>& scenarioHandTable();

/// --name, --output-dir, --duration (a scripted session's: > 0), --dt, --plots.
const OptionTable<ClosedLoopScenario>& scenarioSessionTable();

/// Every scenario option, with units, for --help and config files.
boost::program_options::options_description describeScenario(ClosedLoopScenario& s);

/// Parses the scenario: defaults, then `config_text` (INI), then the --config file if given,
/// then the command line (which wins). Returns false when --help was asked (printed to out).
/// Messages cite a line of `config_text` as `config_source`:line ("apps/panda/panda.ini:13").
bool parseScenario(int argc, const char* const* argv, const std::string& config_text,
                   ClosedLoopScenario& s, std::ostream& out, const std::string& usage,
                   const std::string& config_source = kBuiltinConfigSource);

/// One closed-loop session at one force/moment limit.
struct SessionResult {
  std::string label;
  std::string csv_path, json_path, plot_path;
  TrackingErrorSeries errors;
  std::uint64_t steps = 0, refused_steps = 0;
  double wall_time_s = 0.0;
  double max_speed = 0.0;            ///< max |qd| over all joints (rad/s or m/s)
  double max_limit_violation = 0.0;  ///< max distance beyond a limit (rad or m)
  std::vector<std::uint64_t> steps_at_lower, steps_at_upper;  ///< per joint
  double final_twin_speed = 0.0;                              ///< |qd| at the end
  double end_effector_travel_m = 0.0;                         ///< |p_RE(end) - p_RE(start)|
  std::string summary_text;
};

/// The outputs of one session, staged (created with O_EXCL | O_NOFOLLOW and held open) before
/// any session runs, so that a bad path fails before the first step and a later descriptor
/// shortage (clients of the browser view) cannot lose a session; published when it is done.
struct SessionFiles {
  std::string csv_path, json_path;
  std::unique_ptr<StagedFile> csv, json;
};

/// Creates s.output_dir if missing and stages <output_dir>/<name>[_<label>].csv and .json.
/// Throws std::runtime_error naming the path (StagedFile).
SessionFiles stageSessionFiles(const ClosedLoopScenario& s, const std::string& label);

/// Runs one session and publishes it into `files` (staged by stageSessionFiles); null keeps
/// everything in memory (tests). With a `viewer` every step is shown and the session plays in
/// real time.
SessionResult runSession(const ClosedLoopScenario& s, double max_force_N, double max_moment_Nm,
                         const std::string& label, SessionFiles* files,
                         TwinViewer* viewer = nullptr);

/// The whole app: parse, run one session per force limit, write plots, print a summary.
/// `default_config_source` names the built-in scenario's file in messages (parseScenario).
int runClosedLoopApp(int argc, char** argv, const std::string& app_name,
                     const std::string& description, const std::string& default_config,
                     const std::string& default_config_source = kBuiltinConfigSource);

}  // namespace haptictwin::app
