// Measures of contact meshes and error capture shared by the contact geometry tests
// (test_collision_mesh, test_scene, test_twin_collision).
#pragma once

#include <algorithm>
#include <exception>
#include <functional>
#include <string>

#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/errors.hpp"

namespace haptictwin::test {

/// Signed enclosed volume (m^3): positive for a closed outward mesh.
inline double volumeOf(const CollisionMesh& m) {
  double v6 = 0.0;
  for (const auto& f : m.faces) {
    v6 += m.vertices[f[0]].dot(m.vertices[f[1]].cross(m.vertices[f[2]]));
  }
  return v6 / 6.0;
}

/// Surface area (m^2).
inline double areaOf(const CollisionMesh& m) {
  double a2 = 0.0;
  for (const auto& f : m.faces) {
    a2 += (m.vertices[f[1]] - m.vertices[f[0]]).cross(m.vertices[f[2]] - m.vertices[f[0]]).norm();
  }
  return a2 / 2.0;
}

/// Longest edge (m).
inline double longestEdge(const CollisionMesh& m) {
  double e = 0.0;
  for (const auto& f : m.faces) {
    for (int k = 0; k < 3; ++k) {
      e = std::max(e, (m.vertices[f[k]] - m.vertices[f[(k + 1) % 3]]).norm());
    }
  }
  return e;
}

/// Largest gap (m) between the sphere of radius r about the origin and the mesh's face planes:
/// r minus the least distance of a face plane from the centre.
inline double chordalError(const CollisionMesh& m, double r) {
  double d = 0.0;
  for (const auto& f : m.faces) {
    const Eigen::Vector3d& a = m.vertices[f[0]];
    const Eigen::Vector3d n = (m.vertices[f[1]] - a).cross(m.vertices[f[2]] - a).normalized();
    d = std::max(d, r - n.dot(a));
  }
  return d;
}

/// what() of the exception `f` throws (prefixed "(not a ModelError) " unless it is one), or
/// "(no error)".
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("(not a ModelError) ") + e.what();
  }
  return "(no error)";
}

}  // namespace haptictwin::test
