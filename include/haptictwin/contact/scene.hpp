// The work cell: static obstacles read from a robot-less URDF (docs/contact.md, "The scene").
// Its root link's frame is the twin's base frame R; links hang from it by fixed joints only; every
// <collision> of every link is one obstacle, placed in R by the joint origins and its own origin.
// <visual> elements draw it in the views (a link without visuals is drawn from its collisions).
#pragma once

#include <string>
#include <vector>

#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin {

/// Most obstacles one scene may have (docs/limits.md).
inline constexpr std::size_t kMaxSceneObstacles = 1000;

struct Scene {
  std::string source;  ///< the file as given
  std::string sha256;  ///< of the file's bytes (hex), recorded in sidecars
  /// The obstacles, body -1, X_BS their pose in R (m).
  std::vector<CollisionShape> obstacles;
  /// The scene's visuals as triangle meshes in R (body -1), for the views.
  std::vector<VisualMesh> visuals;
};

/// Reads the scene (the URDF guard of the robot loader: size, depth, tree). Boxes and spheres keep
/// their exact shape in the contact (Brick, Sphere); their mesh is still built, for views and
/// measurements, at the coarser of `resolution_m` and a view resolution (box: its largest edge
/// / 8; sphere: radius / 4), since a table at a contact resolution of 5 mm would be most of a
/// million triangles; a box's mesh is exact at any resolution. Cylinders and meshes are contact
/// meshes refined to `resolution_m` (m). Mesh URIs resolve as the visuals' do through
/// `mesh_lookup` (its urdf_dir should be the scene file's directory). Visuals: each <visual> as
/// the views draw the twin's (primitives flat shaded, mesh files read as the visuals read them,
/// the material colour or 0.7 grey); a link without <visual> is drawn from its collisions in
/// grey. Unlike the twin's visuals, a scene visual that cannot be drawn is an error, not a
/// stand-in. Throws ModelError naming the file and the line (and the link, the joint, the mesh
/// URI and where it was looked for) when the file cannot be read, is not URDF, has a joint that
/// is not fixed (the first by line, and how many: a robot given as a scene), a missing or
/// unreadable or open mesh, a non-positive size, no <collision> at all, or more than
/// kMaxSceneObstacles / kMaxShapeTriangles / kMaxTotalTriangles (all shapes' meshes counted).
Scene loadScene(const std::string& path, double resolution_m, const VisualOptions& mesh_lookup);

}  // namespace haptictwin
