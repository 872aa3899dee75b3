// Internal: finding and reading URDF mesh files with assimp, shared by the visuals
// (visual_model.cpp) and the contact geometry (src/contact). Both read with the same importer
// settings, so a mesh's unit and axes are the same in the views and in the contact: COLLADA
// <unit meter="..."> applied (assimp's default), the COLLADA <up_axis> ignored
// (AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, as RViz and Gazebo do for URDF meshes), node
// transforms inside the file baked into the vertices.
#pragma once

#include <string>
#include <vector>

#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin::detail {

/// Where a URDF mesh URI leads (see resolveMeshFile in visual_model.hpp for the rules).
struct MeshUriResolution {
  std::string path;                ///< the first existing candidate; empty when none exists
  std::vector<std::string> tried;  ///< every candidate, in order
  std::string problem;             ///< why the URI cannot be resolved at all (a bad URI), or ""
};

MeshUriResolution resolveMeshUri(const std::string& uri, const VisualOptions& options);

/// "a, b, c": the candidates of a resolution, for messages.
std::string joinTriedPaths(const std::vector<std::string>& tried);

/// Reads `path` for drawing into `mesh` (appending): triangulated, identical vertices joined,
/// normals generated where the file has none (smoothing up to 60 degrees), vertices scaled per
/// axis by `scale` (-, a negative product mirrors and so flips the triangles). Returns "" on
/// success, else why it failed ("assimp cannot read it: ...", "it has no triangles", more than
/// kMaxVisualMeshTriangles faces, counted before anything is copied).
inline constexpr std::size_t kMaxVisualMeshTriangles = 2000000;
std::string readVisualMeshFile(const std::string& path, const Eigen::Vector3d& scale,
                               VisualMesh& mesh);

/// Reads `path` for contact into `mesh` (replacing it): every mesh of the file in one, vertices
/// merged by position (an STL repeats each vertex per face; normals, texture coordinates and
/// colours are dropped before the merge so that they cannot keep two copies apart), faces that
/// collapse onto an edge by the merge dropped, vertices used by no face left out, coordinates
/// scaled per axis by `scale` in double (a negative product flips the triangles). Returns "" on
/// success, else why it failed. It does not check that the mesh is closed (checkClosedMesh).
std::string readCollisionMeshFile(const std::string& path, const Eigen::Vector3d& scale,
                                  CollisionMesh& mesh);

}  // namespace haptictwin::detail
