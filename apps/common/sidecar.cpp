#include "sidecar.hpp"

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/sha256.hpp"
#include "json_file.hpp"

namespace haptictwin::app {

Json sidecarFields(const Sidecar& s) {
  const TwinParameters& p = s.params;
  Json j = {{"job", s.job},
            {"defined_at", s.defined_at},
            {"model_file", s.model_file},
            {"model_sha256", s.model_sha256},
            {"input", s.input},
            {"input_sha256", s.input_sha256},
            {"input_kind", s.input_kind},
            {"interpolation", s.interpolation},
            {"dt_s", s.dt_s},
            {"q0", std::vector<double>(s.q0.data(), s.q0.data() + s.q0.size())},
            {"parameters",
             {{"m_main_kg", p.m_main_kg},
              {"I_main_kgm2", p.I_main_kgm2},
              {"m_other_kg", p.m_other_kg},
              {"I_other_kgm2", p.I_other_kgm2},
              {"d_joint", p.d_joint},
              {"d_cart_p_Nspm", p.d_cart_p_Nspm},
              {"d_cart_theta_Nmsprad", p.d_cart_theta_Nmsprad},
              {"max_force_N", p.max_force_N},
              {"max_moment_Nm", p.max_moment_Nm},
              {"X_HR", s.X_HR},
              {"X_EF", s.X_EF}}},
            {"settings", s.settings},
            {"outputs", s.outputs}};
  if (s.contact.enabled()) {
    j["scene_file"] = s.contact.scene;
    j["scene_sha256"] = s.scene_sha256;
    if (!s.contact_mesh_sha256.empty()) j["contact_mesh_sha256"] = s.contact_mesh_sha256;
    j["parameters"]["contact"] = contactParametersJson(s.contact);
  }
  if (!s.output_sha256.empty()) j["output_sha256"] = s.output_sha256;
  if (!s.waypoints_sha256.empty()) j["waypoints_sha256"] = s.waypoints_sha256;
  return j;
}

Json toJson(const Sidecar& s, const SessionSummary& summary, const Json& extra) {
  Json j = sidecarFields(s);
  j.update(extra);
  j["summary"] = summary.toJson();
  return j;
}

void writeSidecarJson(std::ostream& out, const Sidecar& s, const SessionSummary& summary,
                      const Json& extra) {
  writeJson(out, toJson(s, summary, extra));
}

void setSceneSource(Sidecar& s, const ContactOptions& o, const ContactModel* contact) {
  s.contact = o;
  s.scene_sha256 = contact != nullptr ? contact->scene.sha256 : "";
  s.contact_mesh_sha256.clear();
  if (contact == nullptr) return;
  for (const auto* shapes : {&contact->scene.obstacles, &contact->twin_shapes}) {
    for (const CollisionShape& shape : *shapes) {
      if (!shape.mesh_file.empty()) s.contact_mesh_sha256[shape.mesh_file] = shape.mesh_sha256;
    }
  }
}

Json contactParametersJson(const ContactOptions& o) {
  Json j = {{"links", o.links}};
  j.update(toJson(o.params));
  return j;
}

std::string modelFileOf(const ModelOptions& model) {
  return model.urdf.empty() ? kBuiltinSource + model.builtin : model.urdf;
}

void setModelSource(Sidecar& s, const ModelOptions& model) {
  const bool builtin = model.urdf.empty();
  s.model_file = modelFileOf(model);
  s.model_sha256 =
      builtin ? sha256Hex(getBuiltinModel(model.builtin).urdf) : sha256HexOfFile(model.urdf);
}

Json readSidecarFile(const std::string& path) {
  return readJsonFile(path, kMaxSidecarBytes, "a sidecar");
}

bool sidecarVouchesFor(const Json& sidecar, const std::string& csv_sha256) {
  if (!sidecar.is_object() || csv_sha256.empty()) return false;
  const auto at = sidecar.find("output_sha256");
  return at != sidecar.end() && at->is_string() && at->get<std::string>() == csv_sha256;
}

bool sidecarVouchesFor(const std::string& sidecar_path, const std::string& csv_path) {
  // A torn, foreign, huge or absent file does not vouch, nor does it beside no CSV.
  try {
    return sidecarVouchesFor(readSidecarFile(sidecar_path), sha256HexOfFile(csv_path));
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace haptictwin::app
