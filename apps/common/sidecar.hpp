// The JSON sidecar written next to every trajectory CSV that a batch job or a live node session
// produces (docs/batch.md): where the trajectory came from, with what model and parameters, so
// that it can be reproduced.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "app_options.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/twin_parameters.hpp"

namespace haptictwin::app {

struct Sidecar {
  std::string job, defined_at;
  std::string model_file, model_sha256;
  std::string input, input_sha256, input_kind, interpolation;
  double dt_s = 0.0;
  Eigen::VectorXd q0;
  TwinParameters params;
  std::string X_HR, X_EF;
  std::map<std::string, std::string> settings;
  std::vector<std::string> outputs;
  /// sha256 of the trajectory CSV (`output`): the sidecar is the completion marker of a batch
  /// job, published last (docs/batch.md). Empty: not written.
  std::string output_sha256;
};

/// Sets s.model_file (the URDF path, or "builtin:<name>") and s.model_sha256 (of the URDF text)
/// from the options that loaded the model: the one place a sidecar names its model.
void setModelSource(Sidecar& s, const ModelOptions& model);

/// The sidecar object (keys in docs/batch.md): `s`'s fields, then `extra`'s members (an object;
/// the node's "node"), then "summary".
Json toJson(const Sidecar& s, const SessionSummary& summary, const Json& extra = Json::object());
/// toJson() written by writeJson().
void writeSidecarJson(std::ostream& out, const Sidecar& s, const SessionSummary& summary,
                      const Json& extra = Json::object());

/// True when `sidecar_path` exists and records the sha256 of `csv_path` as it is now: the pair
/// is one complete publication. False for a CSV without its sidecar, or beside an old one.
bool sidecarVouchesFor(const std::string& sidecar_path, const std::string& csv_path);

}  // namespace haptictwin::app
