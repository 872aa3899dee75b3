// haptictwin-fit's options (docs/fit.md): the programmed robot and its placement (the shared
// model and placement entries), the haptic robot and its IK (option_tables_fit), what to check
// (a sampled workspace, a recorded session), the search, the outputs.
#pragma once

#include <boost/program_options.hpp>
#include <cstdint>
#include <ostream>
#include <string>

#include "app_options.hpp"
#include "option_table.hpp"
#include "option_tables_fit.hpp"

namespace haptictwin::app {

struct FitOptions {
  TwinOptions twin;          ///< only its model and X_HR / X_EF are options here
  bool model_given = false;  ///< a model option typed: else a session's JSON may name it
  bool X_HR_given = false, X_EF_given = false;  ///< else a session's sidecar may record them
  HapticRobotSpec haptic_robot;                 ///< --haptic-robot ...
  IkSettings ik;                                ///< --ik-...
  std::string session;            ///< a recorded session's (or batch job's) CSV; "" none
  std::size_t samples = 2000;     ///< of the PR's joint space (0: none)
  std::uint64_t seed = 1;         ///< of the samples
  double target_coverage = 0.95;  ///< (0, 1]: the workspace fits at or above it
  bool search = false;
  std::string search_x, search_y, search_z, search_yaw;  ///< "lo,hi" (m, rad); "" derived
  std::string search_scales;                             ///< comma list; "" the model's scale only
  std::size_t search_samples = 300;  ///< samples the search evaluates each placement on
  double search_resolution_m = 0.01, search_resolution_rad = 0.02;
  unsigned bins = 8;           ///< slices of each PR joint's range in the report
  unsigned threads = 0;        ///< IK worker threads (0: one per core)
  std::string output = "fit";  ///< stem: <stem>.csv, .png, .json (+ .session.csv)
  bool plot = true;
};

/// The model and placement entries haptictwin-fit takes from twinOptionTable().
const OptionTable<TwinOptions>& fitTwinTable();
/// Every other option of haptictwin-fit: --session ... --plot.
const OptionTable<FitOptions>& fitOptionTable();

/// Parses argv into `o`. False after --help or --list-models (printed on `out`). Throws
/// CommandLineError.
bool parseFitOptions(int argc, const char* const* argv, FitOptions& o, std::ostream& out);

/// "lo,hi" as two finite numbers, lo <= hi; throws std::invalid_argument naming `option`.
std::pair<double, double> parseRangeText(const std::string& option, const std::string& text);

}  // namespace haptictwin::app
