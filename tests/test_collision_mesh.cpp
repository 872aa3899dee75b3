// Contact meshes: tessellated primitives are closed, outward, within their edge and chordal
// bounds and agree with the closed-form volume and area; refinement keeps them closed and their
// volume; open, inside-out and broken meshes are refused by name; contact parameters validate.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "contact_mesh_measures.hpp"
#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/contact/contact_parameters.hpp"
#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {

using test::areaOf;
using test::errorOf;
using test::longestEdge;
using test::volumeOf;

constexpr double kPi = 3.14159265358979323846;

// Every face's normal points away from `centre` (for convex shapes about it): outward.
void expectOutward(const CollisionMesh& m, const Eigen::Vector3d& centre) {
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    const auto& f = m.faces[i];
    const Eigen::Vector3d& a = m.vertices[f[0]];
    const Eigen::Vector3d n = (m.vertices[f[1]] - a).cross(m.vertices[f[2]] - a);
    const Eigen::Vector3d c = (a + m.vertices[f[1]] + m.vertices[f[2]]) / 3.0;
    ASSERT_GT(n.dot(c - centre), 0.0) << "face " << i << " points inward";
  }
}

// Relative slack for sums of many rounded terms (a few hundred thousand faces, each exact to
// 1e-16 relative): 1e-10 is far above the rounding and far below any tessellation effect.
constexpr double kRounding = 1e-10;

TEST(CollisionMesh, BoxIsClosedOutwardExactAndWithinTheEdgeBound) {
  for (const Eigen::Vector3d& size :
       {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(1.0, 0.01, 0.5),
        Eigen::Vector3d(0.004, 0.004, 0.004)}) {
    for (const double res : {0.005, 0.02, 0.1}) {
      SCOPED_TRACE("size " + std::to_string(size.x()) + " res " + std::to_string(res));
      const CollisionMesh m = tessellatePrimitive(ShapeKind::kBox, size, res, "box");
      EXPECT_NO_THROW(checkClosedMesh(m, "box", ""));
      expectOutward(m, Eigen::Vector3d::Zero());
      // Flat faces: the lattice is the box's surface itself, volume and area exact.
      const double v = size.prod();
      const double a = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
      EXPECT_NEAR(volumeOf(m), v, kRounding * v);
      EXPECT_NEAR(areaOf(m), a, kRounding * a);
      EXPECT_LE(longestEdge(m), res * (1.0 + 1e-9));
      const Eigen::Vector3d lo = [&] {
        Eigen::Vector3d l = Eigen::Vector3d::Constant(1e9);
        for (const auto& p : m.vertices) l = l.cwiseMin(p);
        return l;
      }();
      EXPECT_TRUE(lo.isApprox(-0.5 * size, 1e-12)) << lo.transpose();
    }
  }
}

TEST(CollisionMesh, SphereIsClosedOnTheSphereAndBetweenTheBallsOfItsChordalError) {
  for (const double r : {0.002, 0.014, 0.05, 0.3}) {  // 0.014: chordal bound binds at 0.02
    for (const double res : {0.005, 0.02}) {
      SCOPED_TRACE("r " + std::to_string(r) + " res " + std::to_string(res));
      const CollisionMesh m =
          tessellatePrimitive(ShapeKind::kSphere, Eigen::Vector3d(r, 0, 0), res, "sphere");
      EXPECT_NO_THROW(checkClosedMesh(m, "sphere", ""));
      expectOutward(m, Eigen::Vector3d::Zero());
      EXPECT_LE(longestEdge(m), res * (1.0 + 1e-9));
      for (const auto& p : m.vertices) ASSERT_NEAR(p.norm(), r, 1e-12 * r);
      // Chordal error: every face plane at least r - res/8 from the centre.
      double delta = 0.0;
      for (const auto& f : m.faces) {
        const Eigen::Vector3d& a = m.vertices[f[0]];
        const Eigen::Vector3d n = (m.vertices[f[1]] - a).cross(m.vertices[f[2]] - a).normalized();
        delta = std::max(delta, r - n.dot(a));
      }
      EXPECT_LE(delta, res / 8.0);
      // The convex polyhedron contains the ball of radius r - delta and lies in the ball of
      // radius r: volume and area (monotone for convex bodies) lie between theirs.
      const double ri = r - delta;
      EXPECT_LE(volumeOf(m), 4.0 / 3.0 * kPi * r * r * r);
      EXPECT_GE(volumeOf(m), 4.0 / 3.0 * kPi * ri * ri * ri);
      EXPECT_LE(areaOf(m), 4.0 * kPi * r * r);
      EXPECT_GE(areaOf(m), 4.0 * kPi * ri * ri);
    }
  }
}

TEST(CollisionMesh, CylinderIsClosedCentredAndBetweenItsInscribedAndCircumscribedBounds) {
  for (const Eigen::Vector3d& rl : {Eigen::Vector3d(0.05, 0.3, 0), Eigen::Vector3d(0.2, 0.01, 0),
                                    Eigen::Vector3d(0.003, 0.5, 0)}) {
    for (const double res : {0.005, 0.03}) {
      SCOPED_TRACE("r " + std::to_string(rl.x()) + " L " + std::to_string(rl.y()) + " res " +
                   std::to_string(res));
      const CollisionMesh m = tessellatePrimitive(ShapeKind::kCylinder, rl, res, "cylinder");
      EXPECT_NO_THROW(checkClosedMesh(m, "cylinder", ""));
      expectOutward(m, Eigen::Vector3d::Zero());
      EXPECT_LE(longestEdge(m), res * (1.0 + 1e-9));
      const double r = rl.x(), L = rl.y();
      double zmin = 1e9, zmax = -1e9, rmax = 0.0;
      for (const auto& p : m.vertices) {
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
        rmax = std::max(rmax, p.head<2>().norm());
      }
      EXPECT_NEAR(zmin, -0.5 * L, 1e-12);
      EXPECT_NEAR(zmax, 0.5 * L, 1e-12);
      EXPECT_NEAR(rmax, r, 1e-12 * r);
      // The side is a regular N-gon prism inscribed in the circle: its apothem r cos(pi/N) is at
      // least r - res/8 (the chordal bound). The prism contains the cylinder of that radius.
      const double ri = r - res / 8.0;
      EXPECT_LE(volumeOf(m), kPi * r * r * L);
      EXPECT_GE(volumeOf(m), kPi * ri * ri * L);
      EXPECT_LE(areaOf(m), 2.0 * kPi * r * r + 2.0 * kPi * r * L);
      EXPECT_GE(areaOf(m), 2.0 * kPi * ri * ri + 2.0 * kPi * ri * L);
    }
  }
}

TEST(CollisionMesh, PrimitiveSizesAndCountsAreBounded) {
  const std::string nan_box = errorOf([] {
    tessellatePrimitive(ShapeKind::kBox, Eigen::Vector3d(0.1, NAN, 0.1), 0.01, "cell.urdf:7");
  });
  EXPECT_NE(nan_box.find("cell.urdf:7: box size y nan m: must be positive"), std::string::npos)
      << nan_box;
  const std::string neg_sphere = errorOf(
      [] { tessellatePrimitive(ShapeKind::kSphere, Eigen::Vector3d(-0.5, 0, 0), 0.01, "w"); });
  EXPECT_NE(neg_sphere.find("w: sphere radius -0.5 m: must be positive"), std::string::npos)
      << neg_sphere;
  const std::string zero_length = errorOf(
      [] { tessellatePrimitive(ShapeKind::kCylinder, Eigen::Vector3d(0.1, 0, 0), 0.01, "w"); });
  EXPECT_NE(zero_length.find("cylinder length 0 m"), std::string::npos) << zero_length;
  const std::string resolution =
      errorOf([] { tessellatePrimitive(ShapeKind::kBox, Eigen::Vector3d(1, 1, 1), 0.0, "w"); });
  EXPECT_NE(resolution.find("mesh resolution 0 m"), std::string::npos) << resolution;
  // 1 m box at 1 mm: 4 * 3 * 1415^2 = 24 million triangles, refused before any is made.
  for (const ShapeKind kind : {ShapeKind::kBox, ShapeKind::kSphere, ShapeKind::kCylinder}) {
    const std::string big =
        errorOf([&] { tessellatePrimitive(kind, Eigen::Vector3d(1.0, 1.0, 1.0), 0.001, "big"); });
    EXPECT_NE(big.find("kMaxShapeTriangles"), std::string::npos) << toString(kind) << ": " << big;
    EXPECT_NE(big.find("--contact-mesh-resolution"), std::string::npos) << big;
  }
}

// The 12-triangle unit cube, outward.
CollisionMesh coarseCube(double s) {
  CollisionMesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back(s * (i & 1), s * ((i >> 1) & 1), s * ((i >> 2) & 1));
  }
  m.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

TEST(CollisionMesh, RefineKeepsTheSurfaceClosedOrientedAndItsVolume) {
  const CollisionMesh cube = coarseCube(0.3);
  ASSERT_NO_THROW(checkClosedMesh(cube, "cube", ""));
  // A long sliver tetrahedron too: edges of very different lengths in one face.
  CollisionMesh sliver_m;
  sliver_m.vertices = {{0, 0, 0}, {1.0, 0, 0}, {0, 0.02, 0}, {0, 0, 0.05}};
  sliver_m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const CollisionMesh& sliver = sliver_m;
  ASSERT_NO_THROW(checkClosedMesh(sliver, "sliver", ""));
  for (const CollisionMesh* input : {&cube, &sliver}) {
    for (const double res : {0.2, 0.031, 0.01}) {
      SCOPED_TRACE("res " + std::to_string(res));
      const CollisionMesh m = refineMesh(*input, res, "r");
      EXPECT_GT(m.faces.size(), input->faces.size());
      EXPECT_NO_THROW(checkClosedMesh(m, "r", ""));
      EXPECT_LE(longestEdge(m), res * (1.0 + 1e-9));
      // Midpoints lie on the old faces: the same surface, so the same volume and area.
      EXPECT_NEAR(volumeOf(m), volumeOf(*input), kRounding * volumeOf(*input));
      EXPECT_NEAR(areaOf(m), areaOf(*input), kRounding * areaOf(*input));
    }
  }
  // Already fine: unchanged.
  const CollisionMesh same = refineMesh(cube, 1.0, "r");
  EXPECT_EQ(same.faces, cube.faces);
  // Bounded before allocating: the cube at 0.1 mm would need about 1e8 triangles.
  const std::string big = errorOf([&] { refineMesh(cube, 1e-4, "cell.urdf:3"); });
  EXPECT_NE(big.find("cell.urdf:3: "), std::string::npos) << big;
  EXPECT_NE(big.find("kMaxShapeTriangles"), std::string::npos) << big;
}

TEST(CollisionMesh, OpenInsideOutAndBrokenMeshesAreRefusedByName) {
  CollisionMesh open = coarseCube(1.0);
  open.faces.pop_back();  // {1, 7, 5}: edges 1-7 and 5-7 lose a face (5-1... keeps one more)
  const std::string e_open = errorOf([&] { checkClosedMesh(open, "cell.urdf:12", "box.stl"); });
  EXPECT_NE(e_open.find("cell.urdf:12: box.stl: edge 1-5 is used by 1 face: the mesh is open"),
            std::string::npos)
      << e_open;

  CollisionMesh inside_out = coarseCube(1.0);
  for (auto& f : inside_out.faces) std::swap(f[1], f[2]);
  const std::string e_in = errorOf([&] { checkClosedMesh(inside_out, "w", "f.dae"); });
  EXPECT_NE(e_in.find("w: f.dae: the mesh encloses a volume of -1 m^3: it is inside out"),
            std::string::npos)
      << e_in;

  CollisionMesh flipped_one = coarseCube(1.0);
  std::swap(flipped_one.faces[3][1], flipped_one.faces[3][2]);
  const std::string e_flip = errorOf([&] { checkClosedMesh(flipped_one, "w", ""); });
  EXPECT_NE(e_flip.find("used in the same direction by faces"), std::string::npos) << e_flip;
  EXPECT_NE(e_flip.find("not consistently oriented"), std::string::npos) << e_flip;

  CollisionMesh nan_vertex = coarseCube(1.0);
  nan_vertex.vertices[6].y() = INFINITY;
  const std::string e_nan = errorOf([&] { checkClosedMesh(nan_vertex, "w", ""); });
  EXPECT_NE(e_nan.find("w: vertex 6 (0, inf, 1) is not finite"), std::string::npos) << e_nan;

  CollisionMesh flat = coarseCube(1.0);
  flat.vertices[7] = flat.vertices[3];  // faces using 3 and 7 collapse
  const std::string e_flat = errorOf([&] { checkClosedMesh(flat, "w", ""); });
  EXPECT_NE(e_flat.find("has zero area"), std::string::npos) << e_flat;

  CollisionMesh unused = coarseCube(1.0);
  unused.vertices.emplace_back(5, 5, 5);
  const std::string e_unused = errorOf([&] { checkClosedMesh(unused, "w", ""); });
  EXPECT_NE(e_unused.find("vertex 8 is used by no face"), std::string::npos) << e_unused;

  CollisionMesh bad_index = coarseCube(1.0);
  bad_index.faces[0][2] = 8;
  const std::string e_index = errorOf([&] { checkClosedMesh(bad_index, "w", ""); });
  EXPECT_NE(e_index.find("face 0 (vertices 0, 2, 8) has vertex index 8, not in [0, 8)"),
            std::string::npos)
      << e_index;

  CollisionMesh few;
  few.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  few.faces = {{0, 1, 2}};
  EXPECT_NE(errorOf([&] { checkClosedMesh(few, "w", ""); }).find("at least 4"), std::string::npos);
  EXPECT_THROW(checkClosedMesh(open, "w", ""), ModelError);
}

TEST(ContactParameters, DefaultsValidateAndEachBadValueIsNamed) {
  EXPECT_NO_THROW(ContactParameters{}.validate());
  struct Case {
    std::function<void(ContactParameters&)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](ContactParameters& p) { p.stiffness_Npm3 = 0; },
       "contact parameter stiffness_Npm3 0 N/m^3: must be positive and finite"},
      {[](ContactParameters& p) { p.stiffness_Npm3 = INFINITY; }, "stiffness_Npm3 inf N/m^3"},
      {[](ContactParameters& p) { p.dissipation_spm = -1; },
       "dissipation_spm -1 s/m: must be non-negative and finite"},
      {[](ContactParameters& p) { p.mu_static = NAN; }, "mu_static nan: must be non-negative"},
      {[](ContactParameters& p) { p.mu_dynamic = -0.1; }, "mu_dynamic -0.1: must be non-negative"},
      {[](ContactParameters& p) { p.mu_viscous_spm = -2; }, "mu_viscous_spm -2 s/m"},
      {[](ContactParameters& p) { p.mu_dynamic = 0.6; },
       "mu_dynamic 0.6: must be at most mu_static 0.5"},
      {[](ContactParameters& p) { p.transition_velocity_mps = 0; },
       "transition_velocity_mps 0 m/s: must be positive and finite"},
      {[](ContactParameters& p) { p.mesh_resolution_m = -0.001; },
       "mesh_resolution_m -0.001 m: must be positive and finite"},
  };
  for (const Case& c : cases) {
    ContactParameters p;
    c.edit(p);
    try {
      p.validate();
      ADD_FAILURE() << "no error for " << c.expected;
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
    }
  }
  // Through a namer: the option the user typed, no C++ field and no "contact parameter".
  ContactParameters p;
  p.stiffness_Npm3 = -5;
  const ParameterNamer namer = [](const std::string& field) {
    return field == "stiffness_Npm3" ? std::string("--contact-stiffness") : field;
  };
  try {
    p.validate(namer);
    ADD_FAILURE() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "--contact-stiffness -5 N/m^3: must be positive and finite");
  }
}

}  // namespace
}  // namespace haptictwin
