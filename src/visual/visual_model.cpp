#include "haptictwin/visual/visual_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "mesh_file.hpp"
#include "urdf_parse.hpp"

#ifndef HAPTICTWIN_DEFAULT_MESH_PATH
#define HAPTICTWIN_DEFAULT_MESH_PATH ""
#endif

namespace haptictwin {
namespace {
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr int kCylinderSegments = 32;
constexpr int kSphereStacks = 16;
constexpr int kSphereSlices = 32;
constexpr double kStandInRadius = 0.03;  // m, before the model scale
const Eigen::Vector4f kDefaultRgba(0.7f, 0.7f, 0.7f, 1.0f);

std::vector<std::string> splitPath(const std::string& list) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(list);
  while (std::getline(in, item, ':')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// ---- Primitives (in the visual frame, already scaled) -------------------------------------

void addVertex(VisualMesh& mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  mesh.positions.push_back(p.cast<float>());
  mesh.normals.push_back(n.normalized().cast<float>());
}

void addTriangle(VisualMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// Four vertices per face (flat normals), two triangles per face.
void makeBox(VisualMesh& mesh, const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      // u, v span the face so that u x v = n (counter-clockwise seen from outside).
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u[(axis + 1) % 3] = 1.0;
      const Eigen::Vector3d v = n.cross(u);
      const auto base = static_cast<std::uint32_t>(mesh.positions.size());
      const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        addVertex(mesh, (n + c[0] * u + c[1] * v).cwiseProduct(h), n);
      }
      addTriangle(mesh, base, base + 1, base + 2);
      addTriangle(mesh, base, base + 2, base + 3);
    }
  }
}

// Side with smooth normals, flat caps with a centre vertex. No two vertices share both position
// and normal (so joining identical vertices changes nothing).
void makeCylinder(VisualMesh& mesh, double radius, double length) {
  const double hz = 0.5 * length;
  const int n = kCylinderSegments;
  const auto side = static_cast<std::uint32_t>(mesh.positions.size());
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    addVertex(mesh, radius * radial - hz * Eigen::Vector3d::UnitZ(), radial);
    addVertex(mesh, radius * radial + hz * Eigen::Vector3d::UnitZ(), radial);
  }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t b0 = side + 2 * i, t0 = b0 + 1;
    const std::uint32_t b1 = side + 2 * ((i + 1) % n), t1 = b1 + 1;
    addTriangle(mesh, b0, b1, t1);
    addTriangle(mesh, b0, t1, t0);
  }
  for (int sign = -1; sign <= 1; sign += 2) {
    const Eigen::Vector3d normal = sign * Eigen::Vector3d::UnitZ();
    const auto centre = static_cast<std::uint32_t>(mesh.positions.size());
    addVertex(mesh, sign * hz * Eigen::Vector3d::UnitZ(), normal);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * i / n;
      addVertex(mesh, Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), sign * hz),
                normal);
    }
    for (int i = 0; i < n; ++i) {
      const std::uint32_t r0 = centre + 1 + i, r1 = centre + 1 + (i + 1) % n;
      if (sign > 0) {
        addTriangle(mesh, centre, r0, r1);
      } else {
        addTriangle(mesh, centre, r1, r0);
      }
    }
  }
}

// UV sphere: kSphereStacks bands from the +z pole to the -z pole, kSphereSlices around z; one
// vertex per pole, a triangle fan in the two polar bands.
void makeSphere(VisualMesh& mesh, double radius, const Eigen::Vector3d& centre) {
  const auto north = static_cast<std::uint32_t>(mesh.positions.size());
  addVertex(mesh, centre + radius * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
  for (int s = 1; s < kSphereStacks; ++s) {
    const double theta = kPi * s / kSphereStacks;  // from +z
    for (int k = 0; k < kSphereSlices; ++k) {
      const double phi = 2.0 * kPi * k / kSphereSlices;
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                              std::cos(theta));
      addVertex(mesh, centre + radius * d, d);
    }
  }
  const auto south = static_cast<std::uint32_t>(mesh.positions.size());
  addVertex(mesh, centre - radius * Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ());
  // Ring r = 0 .. stacks - 2.
  auto at = [&](int r, int k) {
    return north + 1 + static_cast<std::uint32_t>(r * kSphereSlices + k % kSphereSlices);
  };
  for (int k = 0; k < kSphereSlices; ++k) {
    addTriangle(mesh, north, at(0, k), at(0, k + 1));
    for (int r = 0; r + 1 < kSphereStacks - 1; ++r) {
      addTriangle(mesh, at(r, k), at(r + 1, k), at(r + 1, k + 1));
      addTriangle(mesh, at(r, k), at(r + 1, k + 1), at(r, k + 1));
    }
    addTriangle(mesh, south, at(kSphereStacks - 2, k + 1), at(kSphereStacks - 2, k));
  }
}

// ---- Attaching links to bodies ----------------------------------------------------------

struct Placement {
  int body = -1;
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();  // link frame in the body frame
};

// Every link of the tree with its body and pose in it, in breadth-first order from the bodies'
// first links. The chain's movable joints separate the bodies; every other joint (fixed, or a
// movable joint off the chain, at q = 0) is rigid.
std::vector<std::pair<urdf::LinkConstSharedPtr, Placement>> placeLinks(
    const RobotModel& model, const urdf::ModelInterface& urdf, const std::string& source,
    double scale) {
  std::set<std::string> chain_joints;
  std::deque<urdf::LinkConstSharedPtr> queue;
  std::map<std::string, Placement> placed;
  const urdf::LinkConstSharedPtr base = urdf.getLink(model.getBaseLink());
  if (!base)
    throw ModelError(source + ": base link '" + model.getBaseLink() + "' is not in the URDF");
  if (!urdf.getLink(model.getTipLink())) {
    throw ModelError(source + ": tip link '" + model.getTipLink() + "' is not in the URDF");
  }
  placed[base->name] = Placement{};
  queue.push_back(base);
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    const urdf::JointConstSharedPtr uj = urdf.getJoint(j.name);
    const urdf::LinkConstSharedPtr child = urdf.getLink(j.child_link);
    if (!uj || !child || uj->child_link_name != j.child_link) {
      throw ModelError(source + ": chain joint '" + j.name + "' with child link '" + j.child_link +
                       "' is not in the URDF (not the URDF the model was loaded from?)");
    }
    chain_joints.insert(j.name);
    if (!placed.emplace(child->name, Placement{i, Eigen::Isometry3d::Identity()}).second) {
      throw ModelError(source + ": link '" + child->name + "' starts two bodies");
    }
    queue.push_back(child);
  }
  std::vector<std::pair<urdf::LinkConstSharedPtr, Placement>> out;
  while (!queue.empty()) {
    const urdf::LinkConstSharedPtr link = queue.front();
    queue.pop_front();
    const Placement here = placed.at(link->name);
    out.emplace_back(link, here);
    auto visit = [&](const std::string& name, const Eigen::Isometry3d& X_LN) {
      const urdf::LinkConstSharedPtr next = urdf.getLink(name);
      if (!next || placed.count(name)) return;
      placed[name] = Placement{here.body, here.X_BL * X_LN};
      queue.push_back(next);
    };
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      if (!joint || chain_joints.count(joint->name)) continue;
      visit(joint->child_link_name,
            detail::toIsometry(joint->parent_to_joint_origin_transform, scale));
    }
    const urdf::JointSharedPtr& up = link->parent_joint;
    if (up && !chain_joints.count(up->name)) {
      visit(up->parent_link_name,
            detail::toIsometry(up->parent_to_joint_origin_transform, scale).inverse());
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> defaultMeshSearchPath() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("HAPTICTWIN_MESH_PATH")) out = splitPath(env);
  for (const std::string& dir : splitPath(HAPTICTWIN_DEFAULT_MESH_PATH)) out.push_back(dir);
  return out;
}

std::vector<LinkPlacement> placeUrdfLinks(const RobotModel& model, const std::string& urdf_text,
                                          double length_scale) {
  const std::string source = shownPath(model.getSource());
  const urdf::ModelInterfaceSharedPtr urdf = detail::parseUrdfText(urdf_text, source);
  std::vector<LinkPlacement> out;
  for (const auto& [link, placement] : placeLinks(model, *urdf, source, length_scale)) {
    out.push_back(LinkPlacement{link->name, placement.body, placement.X_BL});
  }
  return out;
}

std::string resolveMeshFile(const std::string& uri, const VisualOptions& options) {
  return detail::resolveMeshUri(uri, options).path;
}

VisualModel loadVisualModel(const RobotModel& model, const std::string& urdf_text,
                            const VisualOptions& options) {
  const std::string source = shownPath(model.getSource());
  const urdf::ModelInterfaceSharedPtr urdf = detail::parseUrdfText(urdf_text, source);

  VisualModel out;
  out.num_bodies = model.getNumJoints();
  const double scale = model.getScale();
  for (const auto& [link, placement] : placeLinks(model, *urdf, source, scale)) {
    std::vector<urdf::VisualSharedPtr> visuals = link->visual_array;
    if (visuals.empty() && link->visual) visuals.push_back(link->visual);
    for (const urdf::VisualSharedPtr& visual : visuals) {
      if (!visual) continue;
      VisualMesh mesh;
      mesh.link = link->name;
      mesh.body = placement.body;
      mesh.X_BV = placement.X_BL * detail::toIsometry(visual->origin, scale);
      const std::string where = "link '" + link->name + "': ";
      if (visual->material) {
        const urdf::Color& c = visual->material->color;
        mesh.rgba = Eigen::Vector4f(c.r, c.g, c.b, c.a);
        // A texture-only material leaves urdfdom's cleared colour (opaque black).
        const bool cleared = c.r == 0.0f && c.g == 0.0f && c.b == 0.0f && c.a == 1.0f;
        if (cleared && !visual->material->texture_filename.empty()) mesh.rgba = kDefaultRgba;
      } else {
        mesh.rgba = kDefaultRgba;
        if (!visual->material_name.empty()) {
          out.warnings.push_back(where + "material '" + visual->material_name +
                                 "' is not defined; using grey");
        }
      }
      std::string stand_in_for;  // set (with a warning) when the geometry cannot be used
      const urdf::Geometry* geometry = visual->geometry.get();
      if (geometry == nullptr) {
        stand_in_for = "(no geometry)";
        out.warnings.push_back(where + "visual without geometry; using a stand-in sphere");
      } else if (geometry->type == urdf::Geometry::BOX) {
        const urdf::Vector3& d = static_cast<const urdf::Box*>(geometry)->dim;
        makeBox(mesh, scale * Eigen::Vector3d(d.x, d.y, d.z));
        mesh.source = "box";
      } else if (geometry->type == urdf::Geometry::CYLINDER) {
        const auto* c = static_cast<const urdf::Cylinder*>(geometry);
        makeCylinder(mesh, scale * c->radius, scale * c->length);
        mesh.source = "cylinder";
      } else if (geometry->type == urdf::Geometry::SPHERE) {
        makeSphere(mesh, scale * static_cast<const urdf::Sphere*>(geometry)->radius,
                   Eigen::Vector3d::Zero());
        mesh.source = "sphere";
      } else if (geometry->type == urdf::Geometry::MESH) {
        const auto* m = static_cast<const urdf::Mesh*>(geometry);
        const detail::MeshUriResolution r = detail::resolveMeshUri(m->filename, options);
        std::string problem;
        if (m->filename.empty()) {
          problem = "mesh without a filename";
        } else if (r.path.empty()) {
          problem = "mesh '" + m->filename + "' not found";
          if (!r.problem.empty()) problem += " (" + r.problem + ")";
          if (!r.tried.empty()) problem += "; looked in: " + detail::joinTriedPaths(r.tried);
        } else {
          const Eigen::Vector3d s = scale * Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
          const std::string why = detail::readVisualMeshFile(r.path, s, mesh);
          if (why.empty()) {
            mesh.source = "mesh " + r.path;
          } else {
            problem = "mesh '" + m->filename + "' (" + r.path + "): " + why;
          }
        }
        if (!problem.empty()) {
          stand_in_for = m->filename;
          out.warnings.push_back(where + problem + "; using a stand-in sphere");
        }
      } else {
        stand_in_for = "(unsupported geometry)";
        out.warnings.push_back(where + "unsupported geometry type " +
                               std::to_string(static_cast<int>(geometry->type)) +
                               "; using a stand-in sphere");
      }
      if (!stand_in_for.empty()) {
        mesh.positions.clear();
        mesh.normals.clear();
        mesh.indices.clear();
        makeSphere(mesh, kStandInRadius * scale, Eigen::Vector3d::Zero());
        mesh.source = "stand-in for " + stand_in_for;
      }
      out.meshes.push_back(std::move(mesh));
    }
  }
  std::stable_sort(out.meshes.begin(), out.meshes.end(),
                   [](const VisualMesh& a, const VisualMesh& b) { return a.body < b.body; });
  return out;
}

std::string urdfDirOf(const std::string& urdf_file) {
  const fs::path dir = fs::path(urdf_file).parent_path();
  return dir.empty() ? "." : dir.string();
}

}  // namespace haptictwin
