// The JSON sidecar written next to every trajectory CSV that a batch job or a live node session
// produces (docs/batch.md): where the trajectory came from, with what model and parameters, so
// that it can be reproduced.
#pragma once

#include <cstddef>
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
  /// The scene and contact options (recorded when contact.enabled(): "scene_file",
  /// "scene_sha256" and parameters.contact); scene_sha256 is of the scene file's bytes as loaded.
  ContactOptions contact;
  std::string scene_sha256;
  /// The collision mesh files (scene's and twin's, resolved path -> sha256 of its bytes as
  /// loaded), recorded as "contact_mesh_sha256" when there are any: they change results.
  std::map<std::string, std::string> contact_mesh_sha256;
  std::map<std::string, std::string> settings;
  std::vector<std::string> outputs;
  /// sha256 of the trajectory CSV (`output`): the sidecar is the completion marker of a batch
  /// job, published last (docs/batch.md). Empty: not written.
  std::string output_sha256;
  /// sha256 of the waypoints file, when the job writes one (waypoint-tolerance > 0); empty: none.
  std::string waypoints_sha256;
};

/// Largest sidecar read back (bytes): a job's is a few KB (a joint's summary is ~300 bytes).
inline constexpr std::size_t kMaxSidecarBytes = std::size_t{16} << 20;

/// The URDF path, or "builtin:<name>": how a sidecar names its model (model_file).
std::string modelFileOf(const ModelOptions& model);

/// Sets s.model_file (the URDF path, or "builtin:<name>") and s.model_sha256 (of the URDF text)
/// from the options that loaded the model: the one place a sidecar names its model.
void setModelSource(Sidecar& s, const ModelOptions& model);

/// Sets s.contact from `o` and s.scene_sha256 from the scene `contact` loaded (null: none).
void setSceneSource(Sidecar& s, const ContactOptions& o, const ContactModel* contact);

/// The contact options as a sidecar records them (parameters.contact): links and every
/// ContactParameters field by its C++ name with its unit (stiffness_Npm3, ...).
Json contactParametersJson(const ContactOptions& o);

/// `s`'s fields as the sidecar names them (no "summary", nothing of toJson()'s `extra`): what
/// --skip-done compares with a recorded sidecar.
Json sidecarFields(const Sidecar& s);

/// The sidecar object (keys in docs/batch.md): `s`'s fields, then `extra`'s members (an object;
/// the node's "node"), then "summary".
Json toJson(const Sidecar& s, const SessionSummary& summary, const Json& extra = Json::object());
/// toJson() written by writeJson().
void writeSidecarJson(std::ostream& out, const Sidecar& s, const SessionSummary& summary,
                      const Json& extra = Json::object());

/// Reads the sidecar `path` through kMaxSidecarBytes (readJsonFile); throws std::runtime_error
/// naming the path when it cannot be read or is not JSON.
Json readSidecarFile(const std::string& path);

/// True when `sidecar` (as read) records `csv_sha256` as its output_sha256: the one test of "a
/// sidecar vouches for its CSV".
bool sidecarVouchesFor(const Json& sidecar, const std::string& csv_sha256);

/// True when `sidecar_path` exists and records the sha256 of `csv_path` as it is now: the pair
/// is one complete publication. False for a CSV without its sidecar, or beside an old one.
bool sidecarVouchesFor(const std::string& sidecar_path, const std::string& csv_path);

}  // namespace haptictwin::app
