#include "urdf_collision.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "../visual/mesh_file.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/util/sha256.hpp"
#include "urdf_parse.hpp"

namespace haptictwin::detail {

UrdfGeometryLines indexGeometryLines(const std::string& xml) {
  UrdfGeometryLines out;
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.RootElement();
  if (doc.Error() || robot == nullptr) return out;  // parseUrdf has refused it already
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    if (name == nullptr) continue;
    auto& collisions = out.collision[name];
    for (const TiXmlElement* c = link->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision")) {
      collisions.push_back(c->Row());
    }
    auto& visuals = out.visual[name];
    for (const TiXmlElement* v = link->FirstChildElement("visual"); v;
         v = v->NextSiblingElement("visual")) {
      visuals.push_back(v->Row());
    }
  }
  return out;
}

std::vector<urdf::CollisionSharedPtr> collisionsOf(const urdf::Link& link) {
  std::vector<urdf::CollisionSharedPtr> out;
  for (const auto& c : link.collision_array) {
    if (c) out.push_back(c);
  }
  if (out.empty() && link.collision) out.push_back(link.collision);
  return out;
}

std::vector<urdf::VisualSharedPtr> visualsOf(const urdf::Link& link) {
  std::vector<urdf::VisualSharedPtr> out;
  for (const auto& v : link.visual_array) {
    if (v) out.push_back(v);
  }
  if (out.empty() && link.visual) out.push_back(link.visual);
  return out;
}

bool primitiveOf(const urdf::Geometry* geometry, double scale, ShapeKind& kind,
                 Eigen::Vector3d& size) {
  if (geometry == nullptr) return false;
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box*>(geometry)->dim;
      kind = ShapeKind::kBox;
      size = scale * Eigen::Vector3d(d.x, d.y, d.z);
      return true;
    }
    case urdf::Geometry::SPHERE:
      kind = ShapeKind::kSphere;
      size = Eigen::Vector3d(scale * static_cast<const urdf::Sphere*>(geometry)->radius, 0.0, 0.0);
      return true;
    case urdf::Geometry::CYLINDER: {
      const auto* c = static_cast<const urdf::Cylinder*>(geometry);
      kind = ShapeKind::kCylinder;
      size = Eigen::Vector3d(scale * c->radius, scale * c->length, 0.0);
      return true;
    }
    default:
      return false;
  }
}

double viewResolution(ShapeKind kind, const Eigen::Vector3d& size) {
  double r = 0.0;
  switch (kind) {
    case ShapeKind::kBox:
      r = size.maxCoeff() / 8.0;
      break;
    case ShapeKind::kSphere:
      r = size.x() / 4.0;
      break;
    case ShapeKind::kCylinder:
      r = std::max(size.x(), 0.5 * size.y()) / 4.0;
      break;
    case ShapeKind::kMesh:
      break;
  }
  // A bad size gets any valid resolution: tessellatePrimitive then names the size.
  return r > 0.0 && std::isfinite(r) ? r : 1.0;
}

CollisionShape makeCollisionShape(const urdf::Collision& collision, const std::string& link,
                                  const std::string& where, const std::string& label,
                                  const Eigen::Isometry3d& X_BL, double scale, double resolution_m,
                                  const VisualOptions& mesh_lookup, CollisionMesh* view) {
  CollisionShape shape;
  shape.link = link;
  shape.where = where;
  shape.X_BS = X_BL * toIsometry(collision.origin, scale);
  const urdf::Geometry* geometry = collision.geometry.get();
  if (geometry == nullptr) throw ModelError(label + ": <collision> without a <geometry>");
  try {
    if (!primitiveOf(geometry, scale, shape.kind, shape.size)) {
      if (geometry->type != urdf::Geometry::MESH) {
        throw ModelError(label + ": unsupported <collision> geometry type " +
                         std::to_string(static_cast<int>(geometry->type)));
      }
      const auto* m = static_cast<const urdf::Mesh*>(geometry);
      shape.kind = ShapeKind::kMesh;
      shape.size = scale * Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
    }
    if (shape.kind != ShapeKind::kMesh) {
      shape.mesh = tessellatePrimitive(shape.kind, shape.size, resolution_m, label);
      if (view != nullptr) {
        *view = tessellatePrimitive(shape.kind, shape.size,
                                    std::max(resolution_m, viewResolution(shape.kind, shape.size)),
                                    label);
      }
      return shape;
    }
  } catch (const std::invalid_argument& e) {
    throw ModelError(e.what());
  }
  const auto* m = static_cast<const urdf::Mesh*>(geometry);
  const std::string uri = "mesh " + quoteInput(m->filename);
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(shape.size[a]) && shape.size[a] != 0.0)) {
      throw ModelError(label + ": " + uri + ": scale " + shortestText(m->scale.x) + " " +
                       shortestText(m->scale.y) + " " + shortestText(m->scale.z) +
                       ": every component must be non-zero and finite");
    }
  }
  if (m->filename.empty()) throw ModelError(label + ": <mesh> without a filename");
  const MeshUriResolution r = resolveMeshUri(m->filename, mesh_lookup);
  if (r.path.empty()) throw ModelError(meshNotFound(label, m->filename, r));
  shape.mesh_file = r.path;
  try {
    shape.mesh_sha256 = sha256HexOfFile(r.path);  // a mesh now changes results: sidecars say which
  } catch (const std::exception& e) {
    throw ModelError(label + ": " + uri + ": " + e.what());
  }
  CollisionMesh read;
  const std::string why = readCollisionMeshFile(r.path, shape.size, read);
  if (!why.empty()) throw ModelError(label + ": " + uri + " (" + shownPath(r.path) + "): " + why);
  checkClosedMesh(read, label + ": " + uri, shownPath(r.path));
  try {
    shape.mesh = refineMesh(read, resolution_m, label + ": " + uri);
  } catch (const std::invalid_argument& e) {
    throw ModelError(e.what());
  }
  if (view != nullptr) *view = std::move(read);
  return shape;
}

std::string meshNotFound(const std::string& label, const std::string& uri,
                         const MeshUriResolution& resolution) {
  std::string problem = label + ": mesh " + quoteInput(uri) + " not found";
  if (!resolution.problem.empty()) problem += " (" + resolution.problem + ")";
  if (!resolution.tried.empty()) problem += "; looked in: " + joinTriedPaths(resolution.tried);
  return problem;
}

void countTriangles(std::size_t& total, const CollisionShape& shape, const std::string& label,
                    const std::string& whose) {
  total += shape.mesh.faces.size();
  if (total > kMaxTotalTriangles) {
    throw ModelError(label + ": " + whose + " contact meshes reach " + std::to_string(total) +
                     " triangles, more than " + std::to_string(kMaxTotalTriangles) +
                     " (kMaxTotalTriangles, docs/limits.md): give a coarser "
                     "--contact-mesh-resolution or simpler meshes");
  }
}

VisualMesh flatVisual(const CollisionMesh& mesh, const std::string& link, int body,
                      const Eigen::Isometry3d& X_BV, const std::string& source) {
  VisualMesh out;
  out.link = link;
  out.body = body;
  out.X_BV = X_BV;
  out.source = source;
  out.positions.reserve(3 * mesh.faces.size());
  out.normals.reserve(3 * mesh.faces.size());
  out.indices.reserve(3 * mesh.faces.size());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3f n =
        (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a).normalized().cast<float>();
    for (int k = 0; k < 3; ++k) {
      out.indices.push_back(static_cast<std::uint32_t>(out.positions.size()));
      out.positions.push_back(mesh.vertices[f[k]].cast<float>());
      out.normals.push_back(n);
    }
  }
  return out;
}

}  // namespace haptictwin::detail
