// Closed triangle meshes for contact: tessellated primitives, refinement to a resolution, and the
// closedness check (docs/contact.md). Every mesh here shares its vertices between faces (Simbody's
// ContactGeometry::TriangleMesh needs a manifold) and is counter-clockwise seen from outside.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/number_text.hpp"

namespace haptictwin {
namespace {

constexpr double kPi = 3.14159265358979323846;
// refineMesh splits an edge only when it is longer than the resolution by more than this
// relative margin: an edge of exactly the resolution, computed with rounding, stays whole.
constexpr double kEdgeSlack = 1e-9;

std::string prefix(const std::string& where) {
  return where.empty() ? "" : where + ": ";
}

[[noreturn]] void tooManyTriangles(const std::string& where, double count, double resolution_m) {
  throw std::invalid_argument(prefix(where) + "the contact mesh at resolution " +
                              shortestText(resolution_m) + " m would have " +
                              shortestText(std::ceil(count)) + " triangles, more than " +
                              std::to_string(kMaxShapeTriangles) +
                              " (kMaxShapeTriangles): give a coarser --contact-mesh-resolution");
}

void requireResolution(double resolution_m, const std::string& where) {
  if (!(resolution_m > 0.0 && std::isfinite(resolution_m))) {
    throw std::invalid_argument(prefix(where) + "mesh resolution " + shortestText(resolution_m) +
                                " m: must be positive and finite");
  }
}

void requireSize(bool ok, const std::string& where, const char* what, double value) {
  if (!ok) {
    throw std::invalid_argument(prefix(where) + what + " " + shortestText(value) +
                                " m: must be positive and finite");
  }
}

bool positiveFinite(double v) {
  return v > 0.0 && std::isfinite(v);
}

// Segments of length at most `h` on a span of `length`; at least `at_least`.
double segmentsFor(double length, double h, double at_least = 1.0) {
  return std::max(at_least, std::ceil(length / h * (1.0 - 1e-12)));
}

// ---- Box: a lattice on the surface, squares of side <= resolution / sqrt(2) -----------------

CollisionMesh makeBox(const Eigen::Vector3d& size, double res, const std::string& where) {
  requireSize(positiveFinite(size.x()), where, "box size x", size.x());
  requireSize(positiveFinite(size.y()), where, "box size y", size.y());
  requireSize(positiveFinite(size.z()), where, "box size z", size.z());
  // Each square is split by a diagonal: spacing h per axis keeps the diagonal within res.
  const double h = res / std::sqrt(2.0);
  const double nd[3] = {segmentsFor(size.x(), h), segmentsFor(size.y(), h),
                        segmentsFor(size.z(), h)};
  const double triangles = 4.0 * (nd[0] * nd[1] + nd[1] * nd[2] + nd[2] * nd[0]);
  if (triangles > static_cast<double>(kMaxShapeTriangles)) tooManyTriangles(where, triangles, res);
  const int n[3] = {static_cast<int>(nd[0]), static_cast<int>(nd[1]), static_cast<int>(nd[2])};

  CollisionMesh mesh;
  // Lattice point (i, j, k) -> vertex index, for surface points only (shared between faces).
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](const std::array<int, 3>& ijk) {
    const auto [it, inserted] = index.emplace(ijk, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) p[a] = size[a] * (static_cast<double>(ijk[a]) / n[a] - 0.5);
      mesh.vertices.push_back(p);
    }
    return it->second;
  };
  mesh.faces.reserve(static_cast<std::size_t>(triangles));
  for (int axis = 0; axis < 3; ++axis) {
    // u, v span the face with u x v = the outward normal (+axis), so (0,0)-(1,0)-(1,1) is
    // counter-clockwise seen from outside; the -axis face swaps u and v.
    const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const int a = side == 1 ? ua : va, b = side == 1 ? va : ua;
      for (int s = 0; s < n[a]; ++s) {
        for (int t = 0; t < n[b]; ++t) {
          auto at = [&](int ds, int dt) {
            std::array<int, 3> ijk{};
            ijk[axis] = side == 1 ? n[axis] : 0;
            ijk[a] = s + ds;
            ijk[b] = t + dt;
            return vertex(ijk);
          };
          const int p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          mesh.faces.push_back({p00, p10, p11});
          mesh.faces.push_back({p00, p11, p01});
        }
      }
    }
  }
  return mesh;
}

// ---- Sphere: a geodesic icosahedron of frequency m, projected onto the sphere ---------------

// The error of a face against the sphere of radius r about the origin: r minus the distance of
// its plane from the centre (the largest gap for a face whose foot point lies inside it, which
// holds for the nearly equilateral faces here; measured, not estimated).
double chordalError(const CollisionMesh& mesh, double r) {
  double worst = 0.0;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d n = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
    worst = std::max(worst, r - std::abs(n.normalized().dot(a)));
  }
  return worst;
}

double longestEdge(const CollisionMesh& mesh) {
  double worst = 0.0;
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      worst = std::max(worst, (mesh.vertices[f[k]] - mesh.vertices[f[(k + 1) % 3]]).norm());
    }
  }
  return worst;
}

CollisionMesh geodesicSphere(double r, int m) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const Eigen::Vector3d ico[12] = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                   {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                   {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  CollisionMesh mesh;
  // A point of face (A, B, C) with integer weights (wa, wb, wc), wa + wb + wc = m, is keyed by
  // its (icosahedron vertex, weight) pairs in vertex order: the same point of two faces that
  // share an edge or a corner gets the same key, so the vertex is shared.
  std::map<std::array<int, 6>, int> index;
  auto vertex = [&](const int abc[3], int wa, int wb, int wc) {
    std::array<std::pair<int, int>, 3> pw = {
        {{wa > 0 ? abc[0] : 99, wa}, {wb > 0 ? abc[1] : 99, wb}, {wc > 0 ? abc[2] : 99, wc}}};
    std::sort(pw.begin(), pw.end());
    const std::array<int, 6> key = {pw[0].first,  pw[0].second, pw[1].first,
                                    pw[1].second, pw[2].first,  pw[2].second};
    const auto [it, inserted] = index.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      const Eigen::Vector3d p = wa * ico[abc[0]] + wb * ico[abc[1]] + wc * ico[abc[2]];
      mesh.vertices.push_back(r * p.normalized());
    }
    return it->second;
  };
  mesh.faces.reserve(20 * static_cast<std::size_t>(m) * m);
  for (const auto& abc : faces) {
    // P(i, j) = ((m - i - j) A + i B + j C) / m keeps the orientation of (A, B, C).
    for (int i = 0; i < m; ++i) {
      for (int j = 0; i + j < m; ++j) {
        const int p = vertex(abc, m - i - j, i, j);
        const int pb = vertex(abc, m - i - j - 1, i + 1, j);
        const int pc = vertex(abc, m - i - j - 1, i, j + 1);
        mesh.faces.push_back({p, pb, pc});
        if (i + j + 2 <= m) {
          const int pbc = vertex(abc, m - i - j - 2, i + 1, j + 1);
          mesh.faces.push_back({pb, pbc, pc});
        }
      }
    }
  }
  return mesh;
}

CollisionMesh makeSphere(double r, double res, const std::string& where) {
  requireSize(positiveFinite(r), where, "sphere radius", r);
  // Icosahedron edge 1.0515 r; at frequency m the projected edges are at most about 1.2x the
  // flat ones, and the chordal error of a face of edge e is about e^2 / (6 r). Start from that
  // estimate and raise m until both bounds hold on the built mesh.
  const double e_edge = res / (1.0515 * 1.25);
  const double e_chord = std::sqrt(6.0 * r * (res / 8.0)) / (1.0515 * 1.25);
  double m = std::max(1.0, std::ceil(r / std::min(e_edge, e_chord)));
  for (int attempt = 0; attempt < 16; ++attempt) {
    if (20.0 * m * m > static_cast<double>(kMaxShapeTriangles)) {
      tooManyTriangles(where, 20.0 * m * m, res);
    }
    CollisionMesh mesh = geodesicSphere(r, static_cast<int>(m));
    if (longestEdge(mesh) <= res && chordalError(mesh, r) <= res / 8.0) return mesh;
    m += std::max(1.0, std::ceil(0.1 * m));
  }
  throw std::logic_error(prefix(where) + "sphere tessellation did not meet its bounds");
}

// ---- Cylinder: rings along z on the side, concentric rings on the caps ----------------------

CollisionMesh makeCylinder(double r, double length, double res, const std::string& where) {
  requireSize(positiveFinite(r), where, "cylinder radius", r);
  requireSize(positiveFinite(length), where, "cylinder length", length);
  const double h = res / std::sqrt(2.0);
  // Around: chord <= h, and the chordal error r (1 - cos(pi / N)) <= res / 8.
  const double cos_bound = 1.0 - res / (8.0 * r);
  const double n_chord = cos_bound > -1.0 ? kPi / std::acos(std::max(-1.0, cos_bound)) : 3.0;
  const double n_around = std::max({8.0, segmentsFor(2.0 * kPi * r, h), std::ceil(n_chord)});
  const double n_along = segmentsFor(length, h);
  const double n_rings = segmentsFor(r, h);  // cap rings, the rim included
  // Side: 2 N M; each cap: sum over rings k = 1..K of (n_k + n_{k-1}) with
  // n_k <= N k / K + 1, at most N K + 2 K.
  const double triangles = 2.0 * n_around * n_along + 2.0 * (n_around * n_rings + 2.0 * n_rings);
  if (triangles > static_cast<double>(kMaxShapeTriangles)) tooManyTriangles(where, triangles, res);
  const int N = static_cast<int>(n_around), M = static_cast<int>(n_along),
            K = static_cast<int>(n_rings);

  CollisionMesh mesh;
  auto ringPoint = [&](double radius, double angle, double z) {
    return Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), z);
  };
  // Side rings l = 0..M at z = -L/2 + L l / M, N vertices each.
  std::vector<int> side_first(M + 1);
  for (int l = 0; l <= M; ++l) {
    side_first[l] = static_cast<int>(mesh.vertices.size());
    const double z = length * (static_cast<double>(l) / M - 0.5);
    for (int i = 0; i < N; ++i) mesh.vertices.push_back(ringPoint(r, 2.0 * kPi * i / N, z));
  }
  for (int l = 0; l < M; ++l) {
    for (int i = 0; i < N; ++i) {
      const int b0 = side_first[l] + i, b1 = side_first[l] + (i + 1) % N;
      const int t0 = side_first[l + 1] + i, t1 = side_first[l + 1] + (i + 1) % N;
      mesh.faces.push_back({b0, b1, t1});  // outward: angle grows counter-clockwise about +z
      mesh.faces.push_back({b0, t1, t0});
    }
  }
  // Caps: ring k (k = 1..K) at radius r k / K with n_k vertices (n_K = N, the side's rim), the
  // centre for k = 0; neighbouring rings are zipped by angle.
  for (int sign = -1; sign <= 1; sign += 2) {
    const double z = 0.5 * sign * length;
    std::vector<int> first(K + 1), count(K + 1);
    first[0] = static_cast<int>(mesh.vertices.size());
    count[0] = 1;
    mesh.vertices.push_back(Eigen::Vector3d(0.0, 0.0, z));
    for (int k = 1; k < K; ++k) {
      count[k] = std::max(3, static_cast<int>(std::ceil(static_cast<double>(N) * k / K)));
      first[k] = static_cast<int>(mesh.vertices.size());
      for (int i = 0; i < count[k]; ++i) {
        mesh.vertices.push_back(ringPoint(r * k / K, 2.0 * kPi * i / count[k], z));
      }
    }
    first[K] = side_first[sign < 0 ? 0 : M];
    count[K] = N;
    auto add = [&](int a, int b, int c) {
      // Counter-clockwise seen from +z for the top cap; reversed for the bottom.
      if (sign > 0) {
        mesh.faces.push_back({a, b, c});
      } else {
        mesh.faces.push_back({a, c, b});
      }
    };
    for (int k = 1; k <= K; ++k) {
      const int na = count[k - 1], nb = count[k];
      auto A = [&](int i) { return first[k - 1] + i % na; };
      auto B = [&](int j) { return first[k] + j % nb; };
      if (na == 1) {
        for (int j = 0; j < nb; ++j) add(A(0), B(j), B(j + 1));
        continue;
      }
      int i = 0, j = 0;
      while (i < na || j < nb) {
        const double next_a = static_cast<double>(i + 1) / na;
        const double next_b = static_cast<double>(j + 1) / nb;
        if (i < na && (j >= nb || next_a < next_b)) {
          add(A(i), B(j), A(i + 1));
          ++i;
        } else {
          add(A(i), B(j), B(j + 1));
          ++j;
        }
      }
    }
  }
  return mesh;
}

std::uint64_t edgeKey(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

}  // namespace

const char* toString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kSphere:
      return "sphere";
    case ShapeKind::kCylinder:
      return "cylinder";
    case ShapeKind::kMesh:
      return "mesh";
  }
  return "?";
}

CollisionMesh tessellatePrimitive(ShapeKind kind, const Eigen::Vector3d& size, double resolution_m,
                                  const std::string& where) {
  requireResolution(resolution_m, where);
  CollisionMesh mesh;
  switch (kind) {
    case ShapeKind::kBox:
      mesh = makeBox(size, resolution_m, where);
      break;
    case ShapeKind::kSphere:
      mesh = makeSphere(size.x(), resolution_m, where);
      break;
    case ShapeKind::kCylinder:
      mesh = makeCylinder(size.x(), size.y(), resolution_m, where);
      break;
    case ShapeKind::kMesh:
      throw std::invalid_argument(prefix(where) +
                                  "tessellatePrimitive: a mesh is not a primitive (read the file)");
  }
  // The cylinder's zipped caps can have an edge a little over the resolution: split those.
  return refineMesh(mesh, resolution_m, where);
}

CollisionMesh refineMesh(const CollisionMesh& input, double resolution_m,
                         const std::string& where) {
  requireResolution(resolution_m, where);
  const double limit = resolution_m * (1.0 + kEdgeSlack);
  CollisionMesh mesh = input;
  if (mesh.faces.size() > kMaxShapeTriangles) {
    tooManyTriangles(where, static_cast<double>(mesh.faces.size()), resolution_m);
  }
  std::unordered_map<std::uint64_t, int> midpoint;
  while (true) {
    // One pass: every edge longer than the limit is split at its midpoint, in both faces that
    // share it (the key is the undirected edge), so the mesh stays closed; each face is cut into
    // 1 + (its split edges) faces that keep its vertex order, so the orientation is kept. The
    // midpoints lie on the old faces: the surface, and so the volume, is unchanged.
    midpoint.clear();
    std::size_t next_faces = 0;
    for (const auto& f : mesh.faces) {
      int split = 0;
      for (int k = 0; k < 3; ++k) {
        const int a = f[k], b = f[(k + 1) % 3];
        if ((mesh.vertices[a] - mesh.vertices[b]).norm() > limit) {
          ++split;
          midpoint.emplace(edgeKey(a, b), -1);
        }
      }
      next_faces += 1 + split;
    }
    if (midpoint.empty()) return mesh;
    if (next_faces > kMaxShapeTriangles) {
      tooManyTriangles(where, static_cast<double>(next_faces), resolution_m);
    }
    for (auto& [key, index] : midpoint) {
      const auto a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
      index = static_cast<int>(mesh.vertices.size());
      mesh.vertices.push_back(0.5 * (mesh.vertices[a] + mesh.vertices[b]));
    }
    std::vector<std::array<int, 3>> faces;
    faces.reserve(next_faces);
    for (const auto& f : mesh.faces) {
      int m[3];  // midpoint of edge (f[k], f[k+1]) or -1
      int split = 0;
      for (int k = 0; k < 3; ++k) {
        const auto it = midpoint.find(edgeKey(f[k], f[(k + 1) % 3]));
        m[k] = it == midpoint.end() ? -1 : it->second;
        split += m[k] >= 0;
      }
      if (split == 0) {
        faces.push_back(f);
      } else if (split == 3) {
        faces.push_back({f[0], m[0], m[2]});
        faces.push_back({m[0], f[1], m[1]});
        faces.push_back({m[2], m[1], f[2]});
        faces.push_back({m[0], m[1], m[2]});
      } else if (split == 1) {
        int k = m[0] >= 0 ? 0 : (m[1] >= 0 ? 1 : 2);
        const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
        faces.push_back({a, m[k], c});
        faces.push_back({m[k], b, c});
      } else {
        // Two split edges: rotate so that the unsplit one is (c, a); (a, b) and (b, c) split.
        int k = m[0] < 0 ? 1 : (m[1] < 0 ? 2 : 0);
        const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
        const int mab = m[k], mbc = m[(k + 1) % 3];
        faces.push_back({mab, b, mbc});
        // The quad a, mab, mbc, c: cut along its shorter diagonal.
        const double d1 = (mesh.vertices[a] - mesh.vertices[mbc]).norm();
        const double d2 = (mesh.vertices[mab] - mesh.vertices[c]).norm();
        if (d1 <= d2) {
          faces.push_back({a, mab, mbc});
          faces.push_back({a, mbc, c});
        } else {
          faces.push_back({a, mab, c});
          faces.push_back({mab, mbc, c});
        }
      }
    }
    mesh.faces = std::move(faces);
  }
}

void checkClosedMesh(const CollisionMesh& mesh, const std::string& where, const std::string& file) {
  const std::string head = prefix(where) + (file.empty() ? "" : file + ": ");
  auto fail = [&](const std::string& what) { throw ModelError(head + what); };
  if (mesh.faces.size() < 4) {
    fail("the mesh has " + std::to_string(mesh.faces.size()) +
         " faces: a closed surface needs at least 4");
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  double extent = 0.0;  // m, the largest coordinate magnitude, for the degenerate-face test
  for (int v = 0; v < nv; ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    if (!p.allFinite()) {
      fail("vertex " + std::to_string(v) + " (" + shortestText(p.x()) + ", " + shortestText(p.y()) +
           ", " + shortestText(p.z()) + ") is not finite");
    }
    extent = std::max(extent, p.cwiseAbs().maxCoeff());
  }
  std::vector<char> used(mesh.vertices.size(), 0);
  // Directed edge -> the face using it.
  std::unordered_map<std::uint64_t, int> directed;
  std::unordered_map<std::uint64_t, int> undirected_count;
  directed.reserve(3 * mesh.faces.size());
  undirected_count.reserve(2 * mesh.faces.size());
  double volume6 = 0.0;  // six times the signed volume, m^3
  // A face is degenerate when its area is below this (m^2): rounding of coordinates of size
  // `extent` leaves about 1e-16 extent^2 of spurious area; well above that, well below any real
  // face of a mesh at a millimetre resolution.
  const double min_double_area = 1e-13 * extent * extent;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    const std::string face = "face " + std::to_string(i) + " (vertices " + std::to_string(f[0]) +
                             ", " + std::to_string(f[1]) + ", " + std::to_string(f[2]) + ")";
    for (int k = 0; k < 3; ++k) {
      if (f[k] < 0 || f[k] >= nv) {
        fail(face + " has vertex index " + std::to_string(f[k]) + ", not in [0, " +
             std::to_string(nv) + ")");
      }
    }
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) fail(face + " repeats a vertex");
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d& b = mesh.vertices[f[1]];
    const Eigen::Vector3d& c = mesh.vertices[f[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > min_double_area)) fail(face + " has zero area (degenerate)");
    volume6 += a.dot(b.cross(c));
    for (int k = 0; k < 3; ++k) {
      used[f[k]] = 1;
      const int from = f[k], to = f[(k + 1) % 3];
      const std::uint64_t key =
          (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) |
          static_cast<std::uint32_t>(to);
      const auto [it, inserted] = directed.emplace(key, static_cast<int>(i));
      if (!inserted) {
        fail("edge " + std::to_string(from) + "-" + std::to_string(to) +
             " is used in the same direction by faces " + std::to_string(it->second) + " and " +
             std::to_string(i) +
             ": the faces are not consistently oriented (or the surface is not a manifold)");
      }
      ++undirected_count[edgeKey(from, to)];
    }
  }
  // The lowest-numbered bad edge, so that the message does not depend on hashing order.
  std::uint64_t bad_key = std::numeric_limits<std::uint64_t>::max();
  int bad_count = 2;
  for (const auto& [key, count] : undirected_count) {
    if (count != 2 && key < bad_key) {
      bad_key = key;
      bad_count = count;
    }
  }
  {
    const std::uint64_t key = bad_key;
    const int count = bad_count;
    if (count != 2) {
      const std::string edge = "edge " + std::to_string(key >> 32) + "-" +
                               std::to_string(key & 0xffffffffu) + " is used by " +
                               std::to_string(count) + (count == 1 ? " face" : " faces");
      fail(edge + (count == 1 ? ": the mesh is open (a hole or a missing face)"
                              : ": the surface is not a manifold"));
    }
  }
  for (int v = 0; v < nv; ++v) {
    if (!used[v]) fail("vertex " + std::to_string(v) + " is used by no face");
  }
  const double volume = volume6 / 6.0;
  if (!(volume > 0.0)) {
    fail("the mesh encloses a volume of " + shortestText(volume) + " m^3: " +
         (volume < 0.0 ? "it is inside out (faces clockwise seen from outside)"
                       : "it must enclose a positive volume"));
  }
}

}  // namespace haptictwin
