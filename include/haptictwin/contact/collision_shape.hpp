// One collision shape of the twin or of the work-cell scene, as URDF <collision> describes it,
// with the closed triangle mesh that Simbody's contact uses for it (docs/contact.md).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

/// A closed, consistently oriented triangle mesh in its shape frame S (m): every edge is shared by
/// exactly two faces, faces counter-clockwise seen from outside (Simbody's
/// ContactGeometry::TriangleMesh requires both).
struct CollisionMesh {
  std::vector<Eigen::Vector3d> vertices;  ///< m, in S
  std::vector<std::array<int, 3>> faces;  ///< indices into `vertices`
};

enum class ShapeKind { kBox, kSphere, kCylinder, kMesh };

/// "box", "sphere", "cylinder", "mesh".
const char* toString(ShapeKind kind);

/// One URDF <collision>, lengths already multiplied by the model scale (twin) or 1 (scene).
struct CollisionShape {
  /// URDF link it belongs to. Scene obstacles: the obstacle's name, which is the link's, or
  /// "<link>/<collision name>" ("<link>/<index>" for an unnamed one, from 0) when the link has
  /// several <collision>s.
  std::string link;
  std::string where;  ///< "<file>:<line>" of the <collision> element, for messages
  ShapeKind kind = ShapeKind::kBox;
  /// box: full edge lengths x, y, z; sphere: (radius, 0, 0); cylinder: (radius, length, 0),
  /// axis z of S as URDF; mesh: the URDF scale per axis times the model scale (non-zero; a
  /// negative product mirrors the mesh, its faces are then reversed). m (mesh: -).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_file;    ///< kMesh: the resolved file (resolveMeshFile)
  std::string mesh_sha256;  ///< kMesh: the sha256 of that file's bytes as loaded
  /// Twin: -1 the fixed base R, i the moving body C_i (the assignment of visual_model.hpp).
  /// Scene: always -1 (obstacles are fixed in R).
  int body = -1;
  /// Pose of the shape frame S in the body frame (C_i, or R for body -1), m.
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
  /// The surface as a closed mesh in S: tessellated primitives and loaded meshes, refined so that
  /// no edge is longer than the resolution it was built with (makeCollisionMesh).
  CollisionMesh mesh;
};

/// Largest number of triangles one shape's refined mesh may have, and all shapes of a twin or a
/// scene together: memory and the contact tracker's build time stay bounded (docs/limits.md).
inline constexpr std::size_t kMaxShapeTriangles = 200000;
inline constexpr std::size_t kMaxTotalTriangles = 1000000;

/// Closed mesh of a primitive (kBox, kSphere, kCylinder) of `size`, every edge at most
/// `resolution_m` (> 0, m) long, vertices shared between faces:
///  - box: each face a lattice of squares of side at most resolution_m / sqrt(2), each split by
///    a diagonal (so the diagonal is within the bound); the surface is the box exactly.
///  - sphere: a geodesic icosahedron of frequency m (20 m^2 faces), vertices projected onto the
///    sphere; m is the smallest (from an estimate upwards) for which the built mesh has every
///    edge within resolution_m and a chordal error (the sphere's radius minus the least distance
///    of a face plane from the centre) of at most resolution_m / 8. The mesh lies between the
///    balls of radius r - resolution_m / 8 and r.
///  - cylinder (axis z, from -length/2 to length/2): N sides with a chord at most
///    resolution_m / sqrt(2) and a chordal error r (1 - cos(pi / N)) at most resolution_m / 8
///    (N >= 8), rings along z, caps of concentric rings zipped by angle; any edge still longer
///    than resolution_m is split (refineMesh).
/// Throws std::invalid_argument naming `where` when a size or the resolution is not positive and
/// finite or the mesh would exceed kMaxShapeTriangles (counted before anything is allocated).
CollisionMesh tessellatePrimitive(ShapeKind kind, const Eigen::Vector3d& size, double resolution_m,
                                  const std::string& where);

/// Splits the long edges of `mesh` until none is longer than `resolution_m` (> 0, m; an edge
/// within 1e-9 relative of it stays whole), keeping it closed and its orientation: in passes,
/// every edge over the bound is cut at its midpoint in both faces that share it, and each face
/// is cut into 2, 3 or 4 faces that keep its vertex order. Midpoints lie on the old faces, so the
/// surface, its volume and its area are unchanged (up to rounding). A mesh already within the
/// bound is returned as it is. Throws std::invalid_argument naming `where` when a pass would
/// exceed kMaxShapeTriangles (counted before the pass allocates).
CollisionMesh refineMesh(const CollisionMesh& mesh, double resolution_m, const std::string& where);

/// Throws ModelError "<where>: <file>: ..." ("<where>: ..." when `file` is empty) naming the first
/// problem unless `mesh` is closed and consistently oriented with a positive enclosed volume (an
/// open or inside-out mesh cannot be a contact surface): at least 4 faces, every vertex finite
/// and used by a face, indices in range, no face with a repeated vertex or zero area, every
/// directed edge used once ("edge 3-7 is used in the same direction by faces 2 and 9: the faces
/// are not consistently oriented"), every undirected edge by exactly two faces ("edge 12-40 is
/// used by 1 face: the mesh is open"; the lowest such edge is named), and a positive signed
/// volume ("... encloses a volume of -0.001 m^3: it is inside out"). These are the conditions
/// Simbody's ContactGeometry::TriangleMesh checks, with our messages.
void checkClosedMesh(const CollisionMesh& mesh, const std::string& where, const std::string& file);

}  // namespace haptictwin
