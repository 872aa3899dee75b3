#include "session_model.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "haptictwin/io/input_file.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/sha256.hpp"

namespace haptictwin::app {

namespace {

constexpr const char* kFix =
    ": give the model with --model or --urdf (with --base, --tip, --scale)";

std::string stringAt(const Json& j, const char* key) {
  const auto at = j.find(key);
  return at != j.end() && at->is_string() ? at->get<std::string>() : std::string();
}

// A relative URDF path is looked up beside the JSON first (a session moved with its URDF),
// then in the working directory; both existing and being different files is refused.
std::string locateUrdf(const std::string& urdf, const std::string& json_path) {
  const std::size_t slash = json_path.rfind('/');
  if (urdf.empty() || urdf[0] == '/' || slash == std::string::npos) return urdf;
  const std::string beside = json_path.substr(0, slash + 1) + urdf;
  const bool beside_ok = inputFileProblem(beside).empty();
  const bool cwd_ok = inputFileProblem(urdf).empty();
  if (!beside_ok) return urdf;
  std::error_code ec;
  if (cwd_ok && !std::filesystem::equivalent(beside, urdf, ec)) {
    throw std::runtime_error(shownPath(json_path) + " names the relative URDF " + shownPath(urdf) +
                             ", which is both beside it (" + shownPath(beside) +
                             ") and in the working directory (" + shownPath(urdf) +
                             "), two different files: give the session's one with --urdf " +
                             shownPath(beside) + " (with --base, --tip, --scale)");
  }
  return beside;
}

// The model object: a program's own sidecar nests it under "model" (model_file, model_sha256,
// base, tip, scale).
const Json* nestedModel(const Json& json) {
  const auto at = json.find("model");
  return at != json.end() && at->is_object() ? &*at : nullptr;
}

}  // namespace

std::string sessionJsonPath(const std::string& csv) {
  const std::string stem = stemOf(csv);
  const std::string own = stem + ".json";
  // A batch job's <stem>.waypoints.csv sits beside the job's <stem>.json.
  constexpr const char* kWaypoints = ".waypoints";
  const std::size_t n = std::char_traits<char>::length(kWaypoints);
  if (stem.size() > n && stem.compare(stem.size() - n, n, kWaypoints) == 0 &&
      !inputFileProblem(own).empty()) {
    return stem.substr(0, stem.size() - n) + ".json";
  }
  return own;
}

SessionModel modelFromSessionJson(const std::string& csv) {
  const std::string path = sessionJsonPath(csv);
  const std::string where = shownPath(path);
  if (const std::string problem = inputFileProblem(path); !problem.empty()) {
    throw std::runtime_error("no model given, and the session's JSON " + where + ": " + problem +
                             kFix);
  }
  std::ifstream in(path, std::ios::binary);
  const Json json = Json::parse(in, nullptr, false);
  if (!json.is_object()) throw std::runtime_error(where + ": not a JSON object" + kFix);
  // haptictwin-run's summary is the object itself; a sidecar holds it under "summary".
  const auto summary_at = json.find("summary");
  const Json* nested = nestedModel(json);
  const Json& top = nested ? *nested : json;
  const Json& summary = nested                                                ? *nested
                        : summary_at != json.end() && summary_at->is_object() ? *summary_at
                                                                              : json;
  std::string model = stringAt(top, "model_file");
  if (model.empty()) model = stringAt(summary, "source");
  if (model.empty()) {
    throw std::runtime_error(where + ": names no model (no model_file or source)" + kFix);
  }
  SessionModel out;
  out.origin = shownPath(path);
  ModelOptions& o = out.options;
  if (model.rfind(kBuiltinSource, 0) == 0) {
    o.builtin = model.substr(std::string(kBuiltinSource).size());
  } else {
    o.urdf = locateUrdf(model, path);
    if (const std::string problem = inputFileProblem(o.urdf); !problem.empty()) {
      throw std::runtime_error(where + " names the URDF " + shownPath(o.urdf) + ": " + problem +
                               kFix);
    }
  }
  const std::string recorded = stringAt(top, "model_sha256");
  if (!recorded.empty()) {
    const std::string now =
        o.urdf.empty() ? sha256Hex(getBuiltinModel(o.builtin).urdf) : sha256HexOfFile(o.urdf);
    if (now != recorded) {
      throw std::runtime_error(where + ": the model " + shownPath(model) +
                               " has changed since the "
                               "session was recorded (sha256 " +
                               recorded + " then, " + now + " now)" + kFix +
                               " if it is still the robot of the session");
    }
  }
  o.base = stringAt(summary, nested ? "base" : "base_link");
  o.tip = stringAt(summary, nested ? "tip" : "tip_link");
  const auto scale = summary.find("scale");
  if (scale != summary.end() && scale->is_number()) o.scale = scale->get<double>();
  return out;
}

SessionPlacement placementFromSessionJson(const std::string& csv) {
  SessionPlacement out;
  const std::string path = sessionJsonPath(csv);
  if (!inputFileProblem(path).empty()) return out;
  std::ifstream in(path, std::ios::binary);
  const Json json = Json::parse(in, nullptr, false);
  if (!json.is_object()) return out;
  const auto parameters = json.find("parameters");
  if (parameters == json.end() || !parameters->is_object()) return out;
  out.X_HR = stringAt(*parameters, "X_HR");
  out.X_EF = stringAt(*parameters, "X_EF");
  out.origin = shownPath(path);
  return out;
}

}  // namespace haptictwin::app
