#include "haptictwin/contact/scene.hpp"

#include <algorithm>
#include <deque>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "../visual/mesh_file.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/util/sha256.hpp"
#include "urdf_collision.hpp"
#include "urdf_parse.hpp"
#include "urdf_text.hpp"

namespace haptictwin {
namespace {

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

std::string lineOf(const std::map<std::string, int>& lines, const std::string& name) {
  const auto it = lines.find(name);
  return it == lines.end() ? std::string() : ":" + std::to_string(it->second);
}

}  // namespace

Scene loadScene(const std::string& path, double resolution_m, const VisualOptions& mesh_lookup) {
  const std::string file = shownPath(path);
  const std::string text = detail::readUrdfFile(path);
  const detail::ParsedUrdf parsed = detail::parseUrdf(text, file);
  const urdf::ModelInterface& urdf = *parsed.model;
  const detail::UrdfGeometryLines lines = detail::indexGeometryLines(text);

  Scene scene;
  scene.source = path;
  scene.sha256 = sha256Hex(text);

  // Fixed joints only: a scene is static. A movable joint means a robot (or a mistake).
  std::vector<std::pair<int, std::string>> movable;  // line, name
  for (const auto& [name, joint] : urdf.joints_) {
    if (joint && joint->type != urdf::Joint::FIXED) {
      const auto it = parsed.index.joint_line.find(name);
      movable.emplace_back(it == parsed.index.joint_line.end() ? 0 : it->second, name);
    }
  }
  if (!movable.empty()) {
    std::sort(movable.begin(), movable.end());
    const auto& [line, name] = movable.front();
    throw ModelError(file + ":" + std::to_string(line) + ": joint " + quoteInput(name) + " is " +
                     jointTypeName(urdf.joints_.at(name)->type) +
                     ": a scene's links hang from its root by fixed joints only" +
                     (movable.size() > 1 ? " (the file has " + std::to_string(movable.size()) +
                                               " movable joints: is it a robot? give a robot "
                                               "with --urdf, a work cell with --scene)"
                                         : std::string(" (make it fixed)")));
  }
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  if (!root) throw ModelError(file + ": the scene has no root link");

  // Poses in R (the root link's frame), breadth-first from the root.
  std::vector<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> links;
  std::deque<std::pair<urdf::LinkConstSharedPtr, Eigen::Isometry3d>> queue;
  queue.emplace_back(root, Eigen::Isometry3d::Identity());
  std::size_t obstacle_count = 0;
  while (!queue.empty()) {
    auto [link, X_RL] = queue.front();
    queue.pop_front();
    obstacle_count += detail::collisionsOf(*link).size();
    links.emplace_back(link, X_RL);
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      if (!joint) continue;
      const urdf::LinkConstSharedPtr child = urdf.getLink(joint->child_link_name);
      if (child) {
        queue.emplace_back(child,
                           X_RL * detail::toIsometry(joint->parent_to_joint_origin_transform, 1.0));
      }
    }
  }
  if (obstacle_count == 0) {
    throw ModelError(file + ": the scene has no <collision> element in any of its " +
                     std::to_string(links.size()) +
                     " links: nothing the twin could touch (give each obstacle a <collision>)");
  }
  if (obstacle_count > kMaxSceneObstacles) {
    throw ModelError(file + ": the scene has " + std::to_string(obstacle_count) +
                     " <collision> elements, more than " + std::to_string(kMaxSceneObstacles) +
                     " (kMaxSceneObstacles, docs/limits.md)");
  }

  std::size_t total_triangles = 0;
  for (const auto& [link, X_RL] : links) {
    const std::vector<urdf::CollisionSharedPtr> collisions = detail::collisionsOf(*link);
    const std::vector<urdf::VisualSharedPtr> visuals = detail::visualsOf(*link);
    const auto cl = lines.collision.find(link->name);
    const std::string link_line = lineOf(parsed.index.link_line, link->name);
    for (std::size_t i = 0; i < collisions.size(); ++i) {
      const urdf::Collision& c = *collisions[i];
      const bool has_line = cl != lines.collision.end() && i < cl->second.size();
      const std::string where = file + (has_line ? ":" + std::to_string(cl->second[i]) : link_line);
      // The obstacle's name: the link, or the link and the collision's name (or index) when the
      // link has several.
      std::string name = link->name;
      if (collisions.size() > 1) name += "/" + (c.name.empty() ? std::to_string(i) : c.name);
      const std::string label = where + ": link " + quoteInput(link->name) +
                                (collisions.size() > 1 ? " <collision> " + quoteInput(name) : "");
      // Boxes and spheres are exact in the contact (Brick, Sphere): their mesh is for views and
      // measurements, built no finer than the view needs (a table at the contact resolution
      // would be most of a million triangles).
      double resolution = resolution_m;
      ShapeKind kind = ShapeKind::kMesh;
      Eigen::Vector3d size;
      if (detail::primitiveOf(c.geometry.get(), 1.0, kind, size) && kind != ShapeKind::kCylinder) {
        resolution = std::max(resolution, detail::viewResolution(kind, size));
      }
      CollisionMesh view;
      CollisionShape shape = detail::makeCollisionShape(c, name, where, label, X_RL, 1.0,
                                                        resolution, mesh_lookup, &view);
      shape.body = -1;
      detail::countTriangles(total_triangles, shape, label, "the scene's");
      if (visuals.empty()) {
        scene.visuals.push_back(detail::flatVisual(
            view, link->name, -1, shape.X_BS, std::string("collision ") + toString(shape.kind)));
      }
      scene.obstacles.push_back(std::move(shape));
    }
    // Visuals: primitives flat shaded at a coarse resolution, mesh files as the twin's visuals
    // read them. A visual that cannot be drawn is an error (no stand-ins in a scene).
    const auto vl = lines.visual.find(link->name);
    for (std::size_t i = 0; i < visuals.size(); ++i) {
      const urdf::Visual& v = *visuals[i];
      const bool has_line = vl != lines.visual.end() && i < vl->second.size();
      const std::string label = file +
                                (has_line ? ":" + std::to_string(vl->second[i]) : link_line) +
                                ": link " + quoteInput(link->name) + " <visual>";
      const Eigen::Isometry3d X_RV = X_RL * detail::toIsometry(v.origin, 1.0);
      const urdf::Geometry* g = v.geometry.get();
      if (g == nullptr) throw ModelError(label + ": no <geometry>");
      VisualMesh mesh;
      if (g->type == urdf::Geometry::MESH) {
        const auto* m = static_cast<const urdf::Mesh*>(g);
        const detail::MeshUriResolution r = detail::resolveMeshUri(m->filename, mesh_lookup);
        if (r.path.empty()) throw ModelError(detail::meshNotFound(label, m->filename, r));
        mesh.link = link->name;
        mesh.body = -1;
        mesh.X_BV = X_RV;
        const std::string why = detail::readVisualMeshFile(
            r.path, Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z), mesh);
        if (!why.empty()) {
          throw ModelError(label + ": mesh " + quoteInput(m->filename) + " (" + shownPath(r.path) +
                           "): " + why);
        }
        mesh.source = "mesh " + r.path;
      } else {
        ShapeKind kind = ShapeKind::kBox;
        Eigen::Vector3d size;
        if (!detail::primitiveOf(g, 1.0, kind, size)) {
          throw ModelError(label + ": unsupported geometry type " +
                           std::to_string(static_cast<int>(g->type)));
        }
        CollisionMesh view;
        try {
          view = tessellatePrimitive(kind, size, detail::viewResolution(kind, size), label);
        } catch (const std::invalid_argument& e) {
          throw ModelError(e.what());
        }
        mesh = detail::flatVisual(view, link->name, -1, X_RV, toString(kind));
      }
      if (v.material) {
        const urdf::Color& col = v.material->color;
        // A texture-only material leaves urdfdom's cleared colour (opaque black): grey, as the
        // twin's visuals do.
        const bool cleared = col.r == 0.0f && col.g == 0.0f && col.b == 0.0f && col.a == 1.0f;
        if (!cleared || v.material->texture_filename.empty()) {
          mesh.rgba = Eigen::Vector4f(col.r, col.g, col.b, col.a);
        }
      }
      scene.visuals.push_back(std::move(mesh));
    }
  }
  return scene;
}

}  // namespace haptictwin
