#include "fit_options.hpp"

#include "haptictwin/fit/placement_search.hpp"
#include "haptictwin/fit/workspace_fit.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/model_limits.hpp"
#include "option_tables.hpp"

namespace haptictwin::app {

namespace po = boost::program_options;

namespace {

using F = FitOptions;

void checkRangeText(const std::string& text) {
  if (!text.empty()) parseRangeText("", text);
}

void checkScalesText(const std::string& text) {
  if (text.empty()) return;
  const std::vector<double> v = parseNumbers("", text, 0);
  if (v.size() > kMaxSearchScales) {
    throw std::invalid_argument(std::to_string(v.size()) + " scales: at most " +
                                std::to_string(kMaxSearchScales));
  }
  for (double s : v) {
    if (!(s >= kMinModelScale && s <= kMaxModelScale)) {
      throw std::invalid_argument("scale " + shortestText(s) + " is outside [" +
                                  shortestText(kMinModelScale) + ", " +
                                  shortestText(kMaxModelScale) + "]");
    }
  }
}

OptionTable<F> makeFitTable() {
  OptionTable<F> t = {
      pathOrNameEntry<F>("session", HT_MEMBER(F, session),
                         "a recorded session's CSV (haptictwin-run, the node, a batch job): "
                         "time_s and q_<joint> per joint; its every row is checked"),
      countEntry<F>("samples", HT_MEMBER(F, samples), kDimensionless,
                    "configurations sampled uniformly from the PR's joint space (0: none)", 0,
                    kMaxFitSamples),
      countEntry<F>("seed", HT_MEMBER(F, seed), kDimensionless, "of the samples", 0, ~0ull),
      numberEntry<F>("target-coverage", HT_MEMBER(F, target_coverage), kDimensionless,
                     "the workspace fits when at least this fraction of it is reachable"),
      flagEntry<F>("search", HT_MEMBER(F, search),
                   "search the X_HR translation and yaw (and --search-scales) of best coverage"),
      textEntry<F>("search-x", HT_MEMBER(F, search_x),
                   "lo,hi of X_HR's x in the search (default: +-half the haptic robot's reach)",
                   checkRangeText, "m"),
      textEntry<F>("search-y", HT_MEMBER(F, search_y),
                   "lo,hi of X_HR's y (default: +-half the reach)", checkRangeText, "m"),
      textEntry<F>("search-z", HT_MEMBER(F, search_z),
                   "lo,hi of X_HR's z (default: +-a quarter of the reach)", checkRangeText, "m"),
      textEntry<F>("search-yaw", HT_MEMBER(F, search_yaw), "lo,hi of X_HR's yaw (default: -pi,pi)",
                   checkRangeText, "rad"),
      textEntry<F>("search-scales", HT_MEMBER(F, search_scales),
                   "the scales searched, comma separated (default: the model's scale)",
                   checkScalesText, kDimensionless),
      countEntry<F>("search-samples", HT_MEMBER(F, search_samples), kDimensionless,
                    "samples each placement of the search is evaluated on", 1, 100000),
      numberEntry<F>("search-resolution", HT_MEMBER(F, search_resolution_m), "m",
                     "the search refines a translation down to this"),
      numberEntry<F>("search-resolution-yaw", HT_MEMBER(F, search_resolution_rad), "rad",
                     "the search refines the yaw down to this"),
      countEntry<F>("bins", HT_MEMBER(F, bins), kDimensionless,
                    "slices of each PR joint's range in the report of where it fails", 1, 1000),
      countEntry<F>("threads", HT_MEMBER(F, threads), kDimensionless,
                    "IK worker threads for the sampled check and the search (0: one per core; "
                    "the results do not depend on it)",
                    0, kMaxFitThreads),
      pathOrNameEntry<F>("output", HT_MEMBER(F, output),
                         "output stem: <stem>.csv, <stem>.png, <stem>.json (and "
                         "<stem>.session.csv with --session)"),
      boolEntry<F>("plot", HT_MEMBER(F, plot),
                   "draw the E positions, reachable or not, as <stem>.png (needs gnuplot)"),
  };
  for (OptionEntry<F>& e : t) {
    if (e.key == "output") e.short_name = 'o';
  }
  return t;
}

}  // namespace

std::pair<double, double> parseRangeText(const std::string& option, const std::string& text) {
  const std::vector<double> v = parseNumbers(option, text, 2);
  if (!(v[0] <= v[1])) {
    throw std::invalid_argument((option.empty() ? "" : option + ": ") + quoteInput(text) +
                                " is not lo,hi with lo <= hi");
  }
  return {v[0], v[1]};
}

const OptionTable<TwinOptions>& fitTwinTable() {
  static const OptionTable<TwinOptions> table = [] {
    OptionTable<TwinOptions> t;
    for (const OptionEntry<TwinOptions>& e : twinOptionTable()) {
      for (const char* key : {"model", "urdf", "base", "tip", "scale", "X_HR", "X_EF"}) {
        if (e.key == key) t.push_back(e);
      }
    }
    return t;
  }();
  return table;
}

const OptionTable<FitOptions>& fitOptionTable() {
  static const OptionTable<FitOptions> table = makeFitTable();
  return table;
}

bool parseFitOptions(int argc, const char* const* argv, FitOptions& o, std::ostream& out) {
  po::options_description fit("Fit check");
  addOptions(fit, fitOptionTable(), o);
  po::options_description pr("Programmed robot and its placement (default model: the session's)");
  addOptions(pr, fitTwinTable(), o.twin);
  po::options_description hr("Haptic robot");
  addOptions(hr, hapticRobotSpecTable(), o.haptic_robot);
  addOptions(hr, ikSettingsTable(), o.ik);
  po::options_description all;
  all.add(fit).add(pr).add(hr);
  po::variables_map vm;
  if (!parseAppOptions(argc, argv, all,
                       "INI-style config file with any of the long options below (key = value); "
                       "the command line wins",
                       "Usage: haptictwin-fit [options]\nDoes the programmed robot, placed at "
                       "X_HR, fit the haptic robot? Samples its workspace (and a recorded "
                       "session), checks every flange pose with the haptic robot's IK, reports "
                       "the coverage and where it fails, and with --search where to put it "
                       "(docs/fit.md).\n",
                       "", "", vm, out)) {
    return false;
  }
  const auto given = [&](const std::string& key) { return vm.count(key) && !vm[key].defaulted(); };
  for (const char* key : {"model", "urdf", "base", "tip", "scale"}) {
    if (given(key)) o.model_given = true;
  }
  o.X_HR_given = given("X_HR");
  o.X_EF_given = given("X_EF");
  checkOptions([&] {
    if (o.samples == 0 && o.session.empty()) {
      throw std::invalid_argument("--samples 0 and no --session: nothing to check");
    }
    if (!o.search) {
      for (const char* key : {"search-x", "search-y", "search-z", "search-yaw", "search-scales",
                              "search-samples", "search-resolution", "search-resolution-yaw"}) {
        if (given(key)) {
          throw std::invalid_argument(std::string("--") + key + " without --search: add --search");
        }
      }
    }
  });
  return true;
}

}  // namespace haptictwin::app
