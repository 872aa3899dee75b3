// The work-cell scene: obstacles and visuals from a robot-less URDF, placed in R; meshes (STL,
// COLLADA) agree with the primitives they model; bad scene files are refused naming the file,
// the line and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "contact_mesh_measures.hpp"
#include "haptictwin/contact/scene.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/util/sha256.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

using test::areaOf;
using test::chordalError;
using test::errorOf;
using test::volumeOf;

constexpr double kPi = 3.14159265358979323846;

std::string contactData(const std::string& name) {
  return test::testDataPath("contact/" + name);
}

VisualOptions lookupBeside(const std::string& file) {
  return VisualOptions{std::filesystem::path(file).parent_path().string(), {}};
}

// 1-based number of the first line of `file` that contains `text`.
int lineOf(const std::string& file, const std::string& text) {
  std::ifstream in(file);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find(text) != std::string::npos) return n;
  }
  ADD_FAILURE() << text << " is not in " << file;
  return -1;
}

const CollisionShape& obstacle(const Scene& s, const std::string& name) {
  for (const CollisionShape& o : s.obstacles) {
    if (o.link == name) return o;
  }
  ADD_FAILURE() << "no obstacle " << name;
  return s.obstacles.front();
}

TEST(Scene, CellObstaclesArePlacedInTheRootFrameByJointAndCollisionOrigins) {
  const std::string path = contactData("cell.urdf");
  const double res = 0.01;
  const Scene s = loadScene(path, res, lookupBeside(path));
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(s.sha256, sha256HexOfFile(path));
  ASSERT_EQ(s.obstacles.size(), 5u);

  // table: joint (0.5, 0, 0.2) rotated 90 degrees about z, then the collision's (0, 0, -0.02).
  const CollisionShape& table = obstacle(s, "table");
  EXPECT_EQ(table.kind, ShapeKind::kBox);
  EXPECT_EQ(table.body, -1);
  EXPECT_TRUE(table.size.isApprox(Eigen::Vector3d(1.2, 0.8, 0.04)));
  EXPECT_TRUE(table.X_BS.translation().isApprox(Eigen::Vector3d(0.5, 0, 0.18), 1e-12));
  EXPECT_TRUE(
      (table.X_BS.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(table.where, path + ":" + std::to_string(lineOf(path, "<collision>")));
  EXPECT_NO_THROW(checkClosedMesh(table.mesh, "table", ""));
  EXPECT_NEAR(volumeOf(table.mesh), 1.2 * 0.8 * 0.04, 1e-12);

  // Two collisions on one link: named by the collision's name, or its index.
  const CollisionShape& post = obstacle(s, "fixtures/post");
  EXPECT_EQ(post.kind, ShapeKind::kCylinder);
  EXPECT_EQ(post.where, path + ":" + std::to_string(lineOf(path, "<collision name=\"post\">")));
  // In R: table joint, then the fixtures joint (0.1, 0.2, 0) in the rotated table frame, then
  // (0, 0, 0.1): x_R = 0.5 - 0.2, y_R = 0.1.
  EXPECT_TRUE(post.X_BS.translation().isApprox(Eigen::Vector3d(0.3, 0.1, 0.3), 1e-12))
      << post.X_BS.translation().transpose();
  EXPECT_NO_THROW(checkClosedMesh(post.mesh, "post", ""));
  const CollisionShape& ball = obstacle(s, "fixtures/1");
  EXPECT_EQ(ball.kind, ShapeKind::kSphere);
  EXPECT_DOUBLE_EQ(ball.size.x(), 0.05);
  EXPECT_TRUE(ball.X_BS.translation().isApprox(Eigen::Vector3d(0.3, 0.3, 0.25), 1e-12))
      << ball.X_BS.translation().transpose();

  const CollisionShape& stl = obstacle(s, "stl_box");
  EXPECT_EQ(stl.kind, ShapeKind::kMesh);
  EXPECT_EQ(stl.mesh_file, contactData("meshes/box.stl"));
  // Refined to the resolution (the file has 12 triangles with 0.22 m diagonals).
  for (const auto& f : stl.mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_LE((stl.mesh.vertices[f[k]] - stl.mesh.vertices[f[(k + 1) % 3]]).norm(),
                res * (1 + 1e-9));
    }
  }
  // A URDF <mesh scale> applies: the radius 0.05 sphere at scale 2.
  const CollisionShape& dae = obstacle(s, "dae_sphere");
  double rmax = 0.0;
  for (const auto& p : dae.mesh.vertices) rmax = std::max(rmax, p.norm());
  EXPECT_NEAR(rmax, 0.1, 1e-6);
  EXPECT_TRUE(dae.size.isApprox(Eigen::Vector3d(2, 2, 2)));

  // Visuals: the table's own (coloured), the dae sphere's own, and grey ones drawn from the
  // collisions of the links without a visual (fixtures: 2, stl_box: 1).
  std::map<std::string, int> per_link;
  for (const VisualMesh& v : s.visuals) {
    ++per_link[v.link];
    EXPECT_EQ(v.body, -1);
    EXPECT_FALSE(v.indices.empty()) << v.link;
    EXPECT_EQ(v.positions.size(), v.normals.size());
  }
  EXPECT_EQ(per_link, (std::map<std::string, int>{
                          {"table", 1}, {"fixtures", 2}, {"stl_box", 1}, {"dae_sphere", 1}}));
  for (const VisualMesh& v : s.visuals) {
    if (v.link == "table") {
      EXPECT_TRUE(v.rgba.isApprox(Eigen::Vector4f(0.6f, 0.4f, 0.2f, 1.0f)));
      EXPECT_TRUE(v.X_BV.isApprox(table.X_BS, 1e-12));
    }
    if (v.link == "fixtures") {
      EXPECT_TRUE(v.rgba.isApprox(Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1)));
    }
  }
}

TEST(Scene, MeshFilesAgreeWithThePrimitivesTheyModelWithinTheResolution) {
  const std::string path = contactData("meshes.urdf");
  const double res = 0.005;
  const Scene s = loadScene(path, res, lookupBeside(path));
  ASSERT_EQ(s.obstacles.size(), 6u);
  // Boxes: flat faces, so only the files' float coordinates differ (relative 6e-8 each; the
  // volume is a product of three: 2e-7 relative, 1e-6 leaves room).
  const double box_v = 0.2 * 0.1 * 0.05;
  for (const std::string name : {"base/box", "stl_box", "dae_box"}) {
    SCOPED_TRACE(name);
    const CollisionShape& o = obstacle(s, name);
    EXPECT_NO_THROW(checkClosedMesh(o.mesh, name, ""));
    EXPECT_NEAR(volumeOf(o.mesh), box_v, 1e-6 * box_v);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const auto& p : o.mesh.vertices) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // COLLADA in millimetres with <unit meter="0.001">: metres, and z stays up (Z_UP ignored,
    // as the visuals do).
    EXPECT_TRUE((hi - lo).isApprox(Eigen::Vector3d(0.2, 0.1, 0.05), 1e-6)) << (hi - lo);
  }
  // The COLLADA box is read for contact exactly as for drawing: same extent in both.
  for (const VisualMesh& v : s.visuals) {
    if (v.link != "dae_box") continue;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9), hi = -lo;
    for (const auto& p : v.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_TRUE((hi - lo).isApprox(Eigen::Vector3f(0.2f, 0.1f, 0.05f), 1e-6f)) << (hi - lo);
  }
  // Spheres: each surface lies within its chordal error of the sphere of radius r (inside it),
  // so two of them differ in volume by at most the area times the sum of their errors.
  const double r = 0.05;
  const CollisionShape& prim = obstacle(s, "base/sphere");
  const double prim_error = chordalError(prim.mesh, r);
  for (const std::string name : {"stl_sphere", "dae_sphere"}) {
    SCOPED_TRACE(name);
    const CollisionShape& o = obstacle(s, name);
    EXPECT_NO_THROW(checkClosedMesh(o.mesh, name, ""));
    const double file_error = chordalError(o.mesh, r);
    EXPECT_GT(file_error, 0.0);
    EXPECT_LT(file_error, 0.001);  // the files' icosphere (320 faces): under 1 mm
    EXPECT_NEAR(volumeOf(o.mesh), volumeOf(prim.mesh),
                4.0 * kPi * r * r * (file_error + prim_error));
    EXPECT_LE(volumeOf(o.mesh), 4.0 / 3.0 * kPi * r * r * r * (1 + 1e-6));
    EXPECT_NEAR(areaOf(o.mesh), areaOf(prim.mesh), 8.0 * kPi * r * (file_error + prim_error));
  }
}

TEST(Scene, BadScenesAreRefusedNamingFileLineAndValue) {
  struct Case {
    std::string file;
    std::string line_text;  // the line the error must name
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"missing_mesh.urdf",
       "<collision>",
       {"link 'base'", "mesh 'meshes/no_such_fixture.stl' not found",
        "looked in: ", contactData("meshes/no_such_fixture.stl")}},
      {"negative_size.urdf",
       "<collision>",
       {"link 'base'", "box size y -0.2 m: must be positive and finite"}},
      {"revolute.urdf",
       "<joint name=\"hinge\"",
       {"joint 'hinge' is revolute", "fixed joints only"}},
      {"open_mesh.urdf",
       "<collision>",
       {"link 'base'", "mesh 'meshes/open_box.stl'", contactData("meshes/open_box.stl"),
        "is used by 1 face: the mesh is open"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = contactData(c.file);
    const std::string e = errorOf([&] { loadScene(path, 0.01, lookupBeside(path)); });
    const std::string head = path + ":" + std::to_string(lineOf(path, c.line_text)) + ": ";
    EXPECT_EQ(e.rfind(head, 0), 0u) << e;
    for (const std::string& x : c.expected) EXPECT_NE(e.find(x), std::string::npos) << e;
  }
  const std::string none = contactData("no_collision.urdf");
  const std::string e_none = errorOf([&] { loadScene(none, 0.01, lookupBeside(none)); });
  EXPECT_EQ(e_none.rfind(none + ": the scene has no <collision> element in any of its 2 links", 0),
            0u)
      << e_none;

  // A robot given as a scene: its movable joints are counted, the first one named with its line.
  const std::string robot = test::modelPath("panda");
  const std::string e_robot = errorOf([&] { loadScene(robot, 0.01, lookupBeside(robot)); });
  EXPECT_EQ(e_robot.rfind(robot + ":" + std::to_string(lineOf(robot, "name=\"panda_joint1\"")) +
                              ": joint 'panda_joint1' is revolute",
                          0),
            0u)
      << e_robot;
  EXPECT_NE(e_robot.find("is it a robot?"), std::string::npos) << e_robot;

  // Not there at all, and not URDF.
  const std::string e_missing = errorOf([] { loadScene("/nonexistent/cell.urdf", 0.01, {}); });
  EXPECT_NE(e_missing.find("/nonexistent/cell.urdf"), std::string::npos) << e_missing;
  const std::string not_urdf = test::writeTempFile("scene_not_urdf.urdf", "<cell/>\n");
  EXPECT_NE(errorOf([&] { loadScene(not_urdf, 0.01, {}); }).find("not a URDF file"),
            std::string::npos);
}

TEST(Scene, ObstacleAndTriangleCountsAreBounded) {
  std::string many = "<robot name=\"many\">\n  <link name=\"base\">\n";
  for (std::size_t i = 0; i <= kMaxSceneObstacles; ++i) {
    many += "    <collision><geometry><sphere radius=\"0.01\"/></geometry></collision>\n";
  }
  many += "  </link>\n</robot>\n";
  const std::string many_path = test::writeTempFile("scene_many.urdf", many);
  const std::string e_many = errorOf([&] { loadScene(many_path, 0.01, {}); });
  EXPECT_NE(e_many.find(many_path + ": the scene has 1001 <collision> elements, more than 1000 "
                                    "(kMaxSceneObstacles"),
            std::string::npos)
      << e_many;

  // One cylinder at a resolution that needs more than kMaxShapeTriangles: refused with the line.
  const std::string big = test::writeTempFile(
      "scene_big.urdf",
      "<robot name=\"big\">\n  <link name=\"base\">\n    <collision><geometry>"
      "<cylinder radius=\"2\" length=\"2\"/></geometry></collision>\n  </link>\n</robot>\n");
  const std::string e_big = errorOf([&] { loadScene(big, 0.005, {}); });
  EXPECT_EQ(e_big.rfind(big + ":3: link 'base': the contact mesh at resolution 0.005 m", 0), 0u)
      << e_big;
  EXPECT_NE(e_big.find("kMaxShapeTriangles"), std::string::npos) << e_big;

  // Cylinders each below the shape bound, together above kMaxTotalTriangles.
  std::string sum = "<robot name=\"sum\">\n  <link name=\"base\">\n";
  for (int i = 0; i < 10; ++i) {  // each about 122,000 triangles at 5 mm
    sum +=
        "    <collision><geometry><cylinder radius=\"0.2\" length=\"0.4\"/></geometry>"
        "</collision>\n";
  }
  sum += "  </link>\n</robot>\n";
  const std::string sum_path = test::writeTempFile("scene_sum.urdf", sum);
  const std::string e_sum = errorOf([&] { loadScene(sum_path, 0.005, {}); });
  EXPECT_NE(e_sum.find("kMaxTotalTriangles"), std::string::npos) << e_sum;
  EXPECT_NE(e_sum.find("triangles, more than 1000000"), std::string::npos) << e_sum;
}

}  // namespace
}  // namespace haptictwin
