// Internal: URDF <collision> and <visual> elements -> CollisionShape and VisualMesh, shared by the
// scene (scene.cpp) and the twin's collision geometry (twin_collision.cpp).
#pragma once

#include <urdf_model/link.h>

#include <map>
#include <string>
#include <vector>

#include "../visual/mesh_file.hpp"
#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin::detail {

/// Line numbers of the <collision> and <visual> children of each direct <robot>/<link>, in
/// document order (urdfdom's collision_array and visual_array keep that order). `xml` has been
/// through parseUrdf.
struct UrdfGeometryLines {
  std::map<std::string, std::vector<int>> collision;
  std::map<std::string, std::vector<int>> visual;
};
UrdfGeometryLines indexGeometryLines(const std::string& xml);

/// The <collision>s of a urdfdom link (collision_array, or the single collision).
std::vector<urdf::CollisionSharedPtr> collisionsOf(const urdf::Link& link);
std::vector<urdf::VisualSharedPtr> visualsOf(const urdf::Link& link);

/// One <collision> as a shape: `scale` multiplies its origin, primitive sizes and mesh vertices;
/// X_BL places its link in the body frame B (translation already scaled). The contact mesh is
/// refined to `resolution_m` (m, after scale). `label` names it in messages ("cell.urdf:12: link
/// 'table'"); `where` is "<file>:<line>". `view` receives the mesh to draw it with when the link
/// has no visual: primitives at a coarse resolution, a mesh file's own triangles. Throws
/// ModelError naming label, the value and the mesh URI (with the places looked).
CollisionShape makeCollisionShape(const urdf::Collision& collision, const std::string& link,
                                  const std::string& where, const std::string& label,
                                  const Eigen::Isometry3d& X_BL, double scale, double resolution_m,
                                  const VisualOptions& mesh_lookup, CollisionMesh* view);

/// "<label>: mesh '<uri>' not found (why); looked in: a, b" for an unresolved mesh URI.
std::string meshNotFound(const std::string& label, const std::string& uri,
                         const MeshUriResolution& resolution);

/// Adds the shape's triangles to `total` and throws ModelError "<label>: <whose> contact meshes
/// reach N triangles, more than kMaxTotalTriangles ..." when it passes the bound.
void countTriangles(std::size_t& total, const CollisionShape& shape, const std::string& label,
                    const std::string& whose);

/// A mesh to draw (flat shaded: three vertices of its own per face, the face normal), grey.
VisualMesh flatVisual(const CollisionMesh& mesh, const std::string& link, int body,
                      const Eigen::Isometry3d& X_BV, const std::string& source);

/// Kind and size (m, times `scale`) of a box, sphere or cylinder; false for anything else.
bool primitiveOf(const urdf::Geometry* geometry, double scale, ShapeKind& kind,
                 Eigen::Vector3d& size);

/// The coarse resolution (m) a primitive is drawn at: an eighth of its largest extent.
double viewResolution(ShapeKind kind, const Eigen::Vector3d& size);

}  // namespace haptictwin::detail
