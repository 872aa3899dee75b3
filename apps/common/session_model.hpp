// The model of a recorded session when haptictwin-program is given none: the one the session's
// own JSON beside the CSV names (haptictwin-run's summary <stem>.json: source, base_link,
// tip_link, scale; a batch job's or the node's sidecar: model_file, model_sha256 and the same
// under "summary"). A URDF whose sha256 no longer matches is refused (docs/program.md, "Model").
#pragma once

#include <string>

#include "app_options.hpp"

namespace haptictwin::app {

/// The model options to load and where they came from ("--model panda", "session.json").
struct SessionModel {
  ModelOptions options;
  std::string origin;
};

/// The JSON beside a session CSV: <stem>.json (for a batch job's <stem>.waypoints.csv without
/// a <stem>.waypoints.json, the job's <stem>.json). A program's <stem>.program.csv has its
/// sidecar <stem>.program.json, whose nested "model" is read.
std::string sessionJsonPath(const std::string& csv);

/// The model of `csv` from its JSON. Throws std::runtime_error naming the JSON and the fix
/// (--model or --urdf) when it is missing, not JSON, names no model, or names a URDF that is
/// missing or whose sha256 differs from the recorded one. A relative URDF is looked up beside
/// the JSON, then in the working directory; both existing as different files is refused.
SessionModel modelFromSessionJson(const std::string& csv);

/// The twin's placement a session was recorded at: a batch job's or the node's sidecar beside
/// the CSV records "parameters" {"X_HR", "X_EF"} (pose texts as the options take them). Empty
/// texts when the JSON is absent or records none (haptictwin-run's summary).
struct SessionPlacement {
  std::string X_HR, X_EF, origin;
};
SessionPlacement placementFromSessionJson(const std::string& csv);

}  // namespace haptictwin::app
