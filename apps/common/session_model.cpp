#include "session_model.hpp"

#include <fstream>
#include <stdexcept>

#include "haptictwin/io/input_file.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/util/sha256.hpp"

namespace haptictwin::app {

namespace {

constexpr const char* kBuiltinPrefix = "builtin:";
constexpr const char* kFix =
    ": give the model with --model or --urdf (with --base, --tip, --scale)";

std::string stringAt(const Json& j, const char* key) {
  const auto at = j.find(key);
  return at != j.end() && at->is_string() ? at->get<std::string>() : std::string();
}

// A relative URDF path is as the recording tool was given it: tried as it is, then beside the
// JSON (a session moved with its URDF).
std::string locateUrdf(const std::string& urdf, const std::string& json_path) {
  if (urdf.empty() || urdf[0] == '/' || inputFileProblem(urdf).empty()) return urdf;
  const std::size_t slash = json_path.rfind('/');
  if (slash == std::string::npos) return urdf;
  const std::string beside = json_path.substr(0, slash + 1) + urdf;
  return inputFileProblem(beside).empty() ? beside : urdf;
}

}  // namespace

std::string sessionJsonPath(const std::string& csv) {
  return stemOf(csv) + ".json";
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
  const Json& summary = summary_at != json.end() && summary_at->is_object() ? *summary_at : json;
  std::string model = stringAt(json, "model_file");
  if (model.empty()) model = stringAt(summary, "source");
  if (model.empty()) {
    throw std::runtime_error(where + ": names no model (no model_file or source)" + kFix);
  }
  SessionModel out;
  out.origin = shownPath(path);
  ModelOptions& o = out.options;
  if (model.rfind(kBuiltinPrefix, 0) == 0) {
    o.builtin = model.substr(std::string(kBuiltinPrefix).size());
  } else {
    o.urdf = locateUrdf(model, path);
    if (const std::string problem = inputFileProblem(o.urdf); !problem.empty()) {
      throw std::runtime_error(where + " names the URDF " + shownPath(o.urdf) + ": " + problem +
                               kFix);
    }
  }
  const std::string recorded = stringAt(json, "model_sha256");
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
  o.base = stringAt(summary, "base_link");
  o.tip = stringAt(summary, "tip_link");
  const auto scale = summary.find("scale");
  if (scale != summary.end() && scale->is_number()) o.scale = scale->get<double>();
  return out;
}

}  // namespace haptictwin::app
