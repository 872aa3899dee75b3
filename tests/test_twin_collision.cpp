// The twin's collision geometry: the PR URDF's <collision>s on the same bodies as its visuals,
// scaled with the model; unknown links and links without collision are refused by name.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "contact_mesh_measures.hpp"
#include "haptictwin/contact/contact_parameters.hpp"
#include "haptictwin/contact/twin_collision.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "haptictwin/visual/visual_model.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

using test::errorOf;
using test::volumeOf;

struct Panda {
  RobotModel model;
  std::string urdf;
  std::string path;
};

Panda loadPanda(double scale) {
  ChainSpec spec = getBuiltinModel("panda").chain;
  spec.scale = scale;
  const std::string path = test::modelPath("panda");
  return {loadRobotModel(path, spec), test::readFile(path), path};
}

TEST(TwinCollision, PandaShapesAttachToTheBodiesOfTheirLinksVisuals) {
  const Panda p = loadPanda(1.0);
  const VisualOptions lookup{test::modelsDir(), {}};
  const std::vector<CollisionShape> shapes =
      loadTwinCollision(p.model, p.urdf, p.path, {}, 0.005, lookup);
  ASSERT_EQ(shapes.size(), 9u);  // every <collision> of models/panda.urdf
  const VisualModel visuals = loadVisualModel(p.model, p.urdf, lookup);
  std::map<std::string, int> visual_body;
  for (const VisualMesh& v : visuals.meshes) visual_body[v.link] = v.body;
  std::set<int> bodies;
  for (const CollisionShape& s : shapes) {
    SCOPED_TRACE(s.link);
    ASSERT_TRUE(visual_body.count(s.link));
    EXPECT_EQ(s.body, visual_body.at(s.link));
    bodies.insert(s.body);
    EXPECT_NO_THROW(checkClosedMesh(s.mesh, s.link, ""));
    EXPECT_EQ(s.where.rfind(shownPath(p.path) + ":", 0), 0u) << s.where;
  }
  // The base (-1) and all seven moving bodies carry collision geometry.
  EXPECT_EQ(bodies, (std::set<int>{-1, 0, 1, 2, 3, 4, 5, 6}));
  // panda_hand sits on the last body, 0.107 m beyond joint 7 (its fixed joints), its box's
  // centre 0.033 m above the hand frame.
  for (const CollisionShape& s : shapes) {
    if (s.link != "panda_hand") continue;
    EXPECT_EQ(s.body, 6);
    EXPECT_EQ(s.kind, ShapeKind::kBox);
    EXPECT_TRUE(s.size.isApprox(Eigen::Vector3d(0.05, 0.2, 0.066)));
    EXPECT_NEAR(s.X_BS.translation().z(), 0.107 + 0.033, 1e-12);
  }
}

TEST(TwinCollision, EveryLengthScalesWithTheModel) {
  const VisualOptions lookup{test::modelsDir(), {}};
  const Panda one = loadPanda(1.0);
  const Panda half = loadPanda(0.5);
  const double res = 0.01;
  const auto s1 = loadTwinCollision(one.model, one.urdf, one.path, {}, res, lookup);
  const auto s2 = loadTwinCollision(half.model, half.urdf, half.path, {}, 0.5 * res, lookup);
  ASSERT_EQ(s1.size(), s2.size());
  for (std::size_t i = 0; i < s1.size(); ++i) {
    SCOPED_TRACE(s1[i].link);
    EXPECT_EQ(s1[i].link, s2[i].link);
    EXPECT_EQ(s1[i].body, s2[i].body);
    EXPECT_TRUE((0.5 * s1[i].size).isApprox(s2[i].size));
    EXPECT_LE((0.5 * s1[i].X_BS.translation() - s2[i].X_BS.translation()).norm(), 1e-12)
        << s1[i].X_BS.translation().transpose() << " vs " << s2[i].X_BS.translation().transpose();
    EXPECT_TRUE(s1[i].X_BS.linear().isApprox(s2[i].X_BS.linear(), 1e-12));
    // The resolution scaled too: the same tessellation, every vertex halved, volume / 8.
    ASSERT_EQ(s1[i].mesh.faces, s2[i].mesh.faces);
    EXPECT_NEAR(volumeOf(s2[i].mesh), volumeOf(s1[i].mesh) / 8.0, 1e-12 * volumeOf(s1[i].mesh));
  }
}

TEST(TwinCollision, SelectedLinksOnlyAndBadNamesAreRefused) {
  const VisualOptions lookup{test::modelsDir(), {}};
  const Panda p = loadPanda(1.0);
  const auto hand =
      loadTwinCollision(p.model, p.urdf, p.path, {"panda_hand", "panda_link7"}, 0.01, lookup);
  ASSERT_EQ(hand.size(), 2u);
  std::set<std::string> names;
  for (const CollisionShape& s : hand) names.insert(s.link);
  EXPECT_EQ(names, (std::set<std::string>{"panda_hand", "panda_link7"}));

  const std::string e_unknown =
      errorOf([&] { loadTwinCollision(p.model, p.urdf, p.path, {"panda_link9"}, 0.01, lookup); });
  EXPECT_NE(e_unknown.find("link 'panda_link9', which is not in the URDF"), std::string::npos)
      << e_unknown;
  EXPECT_NE(e_unknown.find("did you mean"), std::string::npos) << e_unknown;
  EXPECT_NE(e_unknown.find("did you mean 'panda_link0'"), std::string::npos) << e_unknown;
  EXPECT_EQ(e_unknown.rfind(shownPath(p.path) + ": ", 0), 0u) << e_unknown;

  // panda_link8 (the flange frame) has a visual but no collision.
  const std::string e_none =
      errorOf([&] { loadTwinCollision(p.model, p.urdf, p.path, {"panda_link8"}, 0.01, lookup); });
  EXPECT_NE(e_none.find(":234: link 'panda_link8' is named in --contact-links but has no "
                        "<collision>"),
            std::string::npos)
      << e_none;
}

TEST(TwinCollision, MeshCollisionsScaleTheirVerticesAndReportMissingFiles) {
  const std::string urdf = R"(<robot name="arm">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">
    <collision>
      <origin xyz="0.1 0 0"/>
      <geometry><mesh filename="box.stl" scale="1 2 1"/></geometry>
    </collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="arm"/><child link="tip"/><axis xyz="0 0 1"/><origin xyz="0.3 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="tip">
    <collision><geometry><mesh filename="missing.stl"/></geometry></collision>
  </link>
</robot>
)";
  const RobotModel model = loadRobotModelFromString(urdf, "arm.urdf", {"base", "tip", 2.0});
  const VisualOptions lookup{test::testDataPath("contact/meshes"), {}};
  const auto shapes = loadTwinCollision(model, urdf, "arm.urdf", {"arm"}, 0.02, lookup);
  ASSERT_EQ(shapes.size(), 1u);
  const CollisionShape& s = shapes[0];
  EXPECT_EQ(s.body, 0);
  EXPECT_EQ(s.kind, ShapeKind::kMesh);
  EXPECT_TRUE(s.size.isApprox(Eigen::Vector3d(2, 4, 2)));  // URDF scale times model scale
  EXPECT_TRUE(s.X_BS.translation().isApprox(Eigen::Vector3d(0.2, 0, 0), 1e-12));
  // box.stl is 0.2 x 0.1 x 0.05 m: scaled (2, 4, 2) it is 0.4 x 0.4 x 0.1.
  EXPECT_NEAR(volumeOf(s.mesh), 0.4 * 0.4 * 0.1, 1e-6 * 0.016);
  EXPECT_EQ(s.where, "arm.urdf:8");

  const std::string e =
      errorOf([&] { loadTwinCollision(model, urdf, "arm.urdf", {}, 0.02, lookup); });
  EXPECT_EQ(e.rfind("arm.urdf:18: link 'tip': mesh 'missing.stl' not found; looked in: " +
                        test::testDataPath("contact/meshes/missing.stl"),
                    0),
            0u)
      << e;
}

}  // namespace
}  // namespace haptictwin

namespace haptictwin {
namespace {

// Prints the sizes docs/limits.md quotes (no timing is asserted).
TEST(TwinCollision, MeasureTriangleCountsAndBuildTimes) {
  const Panda p = loadPanda(1.0);
  const ContactParameters defaults;
  const auto shapes = loadTwinCollision(p.model, p.urdf, p.path, {}, defaults.mesh_resolution_m,
                                        {test::modelsDir(), {}});
  std::size_t total = 0;
  for (const CollisionShape& s : shapes) total += s.mesh.faces.size();
  std::printf("measure: panda collision at %g m: %zu shapes, %zu triangles\n",
              defaults.mesh_resolution_m, shapes.size(), total);
  EXPECT_LT(total, kMaxTotalTriangles);
  const CollisionMesh cyl =
      tessellatePrimitive(ShapeKind::kCylinder, Eigen::Vector3d(0.2, 0.4, 0), 0.005, "cyl");
  std::printf("measure: cylinder r 0.2 m, length 0.4 m at 0.005 m: %zu triangles\n",
              cyl.faces.size());
  const auto start = std::chrono::steady_clock::now();
  const CollisionMesh big =
      tessellatePrimitive(ShapeKind::kSphere, Eigen::Vector3d(0.33, 0, 0), 0.005, "sphere");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("measure: sphere r 0.33 m at 0.005 m: %zu triangles in %.2f s\n", big.faces.size(),
              seconds);
  EXPECT_LE(big.faces.size(), kMaxShapeTriangles);
}

}  // namespace
}  // namespace haptictwin
