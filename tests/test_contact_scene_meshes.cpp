// Mesh obstacles against primitive obstacles of the same shape, through the scene loader
// (loadScene) and the Simbody engine's contact (docs/contact.md, "The scene"): a one-joint twin,
// a 0.1 x 0.1 x 0.04 m box on a vertical prismatic joint, is pushed down with a constant force
// onto one obstacle (tests/data/contact_scene/*.urdf, meshes from tools/make_cell_meshes.py):
//  - the same 0.2 x 0.2 x 0.1 m box as a URDF <box>, an STL mesh and a COLLADA mesh,
//  - a sphere of radius 0.05 m as a URDF <sphere> and as an STL mesh (48 segments, 24 rings),
// and its height at rest must agree between the primitive and the mesh within what the meshes'
// geometry allows (derived below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "haptictwin/contact/scene.hpp"
#include "haptictwin/contact/twin_collision.hpp"
#include "haptictwin/engine/engine_options.hpp"
#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin {
namespace {

const std::string kData = std::string(HAPTICTWIN_SOURCE_DIR) + "/tests/data/contact_scene/";

// The twin: R's z up; the joint "lift" moves the tool along z from 0.2 m; the tool's collision
// box is centred on the tool frame E, its bottom face 0.02 m below E.
const char kSliderUrdf[] = R"(<?xml version="1.0"?>
<robot name="slider">
  <link name="base"/>
  <joint name="lift" type="prismatic">
    <parent link="base"/><child link="tool"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="1"/>
  </joint>
  <link name="tool">
    <collision><geometry><box size="0.1 0.1 0.04"/></geometry></collision>
  </link>
</robot>
)";
constexpr double kJointHeight_m = 0.2, kToolHalfHeight_m = 0.02, kToolSide_m = 0.1;
constexpr double kObstacleTop_m = 0.05;  // every obstacle's highest point
constexpr double kPush_N = 20.0;
constexpr double kDt_s = 1e-3;

// The twin settles under a Cartesian damping of 1400 N s/m (the default 17 would take 20 s), near
// the critical damping of the sphere's rest (2 sqrt(K m) = 1.4e3 N s/m: K = 2 F / d = 1.6e4 N/m,
// the foundation's F = k pi R d^2 at d = 2.5 mm, on the 30 kg artificial mass), so that the
// twin comes to rest in 1 s instead of the several seconds an underdamped push would ring for
// (this keeps the test at a few seconds). The push drives the tool in at no more than
// F / b = 14 mm/s; at rest the slowest mode decays at b / 2m - sqrt((b / 2m)^2 - K / m) = 18 /s
// on the sphere (b = 1400 + c F = 1420 N s/m), and at b / 2m = 24 /s on the box (K = k A =
// 2e5 N/m, underdamped, rest 0.1 mm). In that mode the distance left to rest is the speed over
// the rate, so the tests check the end speed against kSettledSpeed_mps = 18 /s * kSettled_m:
// the tool is then within kSettled_m of its rest, which the assertions take as the settling
// allowance. (Measured: 1.1e-8 m/s after 1 s on the sphere, 1e-8 m apart from 2 s.)
constexpr double kCartesianDamping_Nspm = 1400.0;
constexpr int kSteps = 1000;
constexpr double kSettled_m = 1e-7;
constexpr double kSettledSpeed_mps = 18.0 * kSettled_m;
// The tool's contact mesh is refined to 1 cm, not the default 5 mm, which keeps the tests short:
// the tool is a box, whose flat faces are exact at any resolution, and the obstacles are exact
// (a Brick, a Sphere) or meshes whose own faces are refined to the same 1 cm (the STL sphere's
// 6.5 mm edges are not split at all: its chordal deviation s below is the mesh file's).
constexpr double kToolResolution_m = 0.01;

struct Rest {
  double height_m = 0.0;  // of the tool's bottom face at the end
  double speed_mps = 0.0;
  ContactReport report;
  Scene scene;
};

// From rest with the tool's bottom face just touching the obstacle's top, `steps` cycles of
// kPush_N down at E.
Rest pushOnto(const std::string& scene_file, int steps, double resolution) {
  auto model =
      std::make_shared<const RobotModel>(loadRobotModelFromString(kSliderUrdf, "slider.urdf"));
  auto contact = std::make_shared<ContactModel>();
  contact->params.mesh_resolution_m = resolution;
  contact->params.dissipation_spm = 1.0;  // s/m: the settling derivation above takes c F = 20 N s/m
  const double resolution_m = resolution * model->getScale();
  contact->twin_shapes =
      loadTwinCollision(*model, kSliderUrdf, "slider.urdf", {}, resolution_m, VisualOptions{});
  VisualOptions next_to_the_scene;
  next_to_the_scene.urdf_dir = kData;
  contact->scene = loadScene(kData + scene_file, resolution_m, next_to_the_scene);
  EngineOptions options(EngineKind::kSimbody);
  options.contact = contact;
  TwinParameters params;
  params.d_cart_p_Nspm = kCartesianDamping_Nspm;
  std::unique_ptr<Engine> engine = makeEngine(model, params, options);
  Eigen::VectorXd q(1), qd = Eigen::VectorXd::Zero(1);
  q[0] = kObstacleTop_m + kToolHalfHeight_m - kJointHeight_m;  // touching, no penetration
  engine->setState(0.0, q, qd);
  // Touching: against a mesh Simbody's tracker may already count the coplanar faces (1.5e-4 N
  // was seen), nothing near the push.
  EXPECT_LT(engine->getContactReport().normal_force_N, 1e-4 * kPush_N) << scene_file;
  Vector6d push = Vector6d::Zero();
  push[2] = -kPush_N;
  for (int k = 0; k < steps; ++k) engine->step(kDt_s, push);
  EXPECT_EQ(engine->getNumFailedSteps(), 0u) << scene_file;
  Rest r;
  r.height_m = engine->getX_RE().translation().z() - kToolHalfHeight_m;
  r.speed_mps = std::abs(engine->getQd()[0]);
  r.report = engine->getContactReport();
  r.scene = contact->scene;
  return r;
}

TEST(ContactSceneMeshes, BoxAsPrimitiveStlAndDaeRestAtTheSameHeight) {
  const Rest prim = pushOnto("box_primitive.urdf", kSteps, kToolResolution_m);
  // The brick is exact and the tool's 0.1 x 0.1 m bottom face lies wholly on its top: the
  // elastic foundation carries F = k A d, d = F / (k A) (0.1 mm at k = 2e7 N/m^3).
  const double k = ContactParameters{}.stiffness_Npm3;
  const double d = kPush_N / (k * kToolSide_m * kToolSide_m);
  EXPECT_GT(prim.report.count, 0);
  EXPECT_NEAR(prim.report.normal_force_N, kPush_N, kPush_N * 1e-3);
  EXPECT_NEAR(prim.height_m, kObstacleTop_m - d, kSettled_m);
  EXPECT_NEAR(prim.report.max_penetration_m, d, kSettled_m);
  EXPECT_LT(prim.speed_mps, kSettledSpeed_mps);
  // A flat-faced box mesh is the same surface as the brick: its faces lie on the box's planes
  // (the refinement splits edges within them), and the springs live on the tool's faces, each
  // pushed by the obstacle's exact nearest point (docs/contact.md, "Mesh obstacles"), the same
  // point as the brick's under the tool. So nothing but the settling separates the rest heights.
  const double mesh_bound = 2 * kSettled_m;
  for (const char* file : {"box_stl.urdf", "box_dae.urdf"}) {
    const Rest mesh = pushOnto(file, kSteps, kToolResolution_m);
    ASSERT_EQ(mesh.scene.obstacles.size(), 1u) << file;
    EXPECT_EQ(mesh.scene.obstacles[0].kind, ShapeKind::kMesh) << file;
    EXPECT_GT(mesh.report.count, 0) << file;
    EXPECT_NEAR(mesh.report.normal_force_N, kPush_N, kPush_N * 1e-3) << file;
    EXPECT_NEAR(mesh.height_m, prim.height_m, mesh_bound) << file;
    EXPECT_LT(mesh.speed_mps, kSettledSpeed_mps) << file;
    std::printf("%s: rest %.9f m, primitive %.9f m (bound %.3g m)\n", file, mesh.height_m,
                prim.height_m, mesh_bound);
  }
}

TEST(ContactSceneMeshes, SphereAsPrimitiveAndStlRestWithinTheMeshesDeviation) {
  const Rest prim = pushOnto("sphere_primitive.urdf", kSteps, kToolResolution_m);
  const Rest mesh = pushOnto("sphere_stl.urdf", kSteps, kToolResolution_m);
  ASSERT_EQ(mesh.scene.obstacles.size(), 1u);
  // Every vertex of the mesh lies on the sphere (radius R about its centre c) and every face is
  // a plane chord inside it, so the mesh surface lies between R - s and R from c, with s the
  // deepest face: s = max over faces of R - n . (v0 - c), n the face's unit outward normal.
  // The mesh's depth at any point of the tool's face is therefore the sphere's depth minus
  // between 0 and s; the foundation's force grows with depth, so the mesh holds the tool lower
  // than the sphere, by at most s.
  const CollisionShape& sphere = mesh.scene.obstacles[0];
  const double R = 0.05;
  double s = 0.0;
  for (const auto& f : sphere.mesh.faces) {
    const Eigen::Vector3d& a = sphere.mesh.vertices[f[0]];
    const Eigen::Vector3d& b = sphere.mesh.vertices[f[1]];
    const Eigen::Vector3d& c = sphere.mesh.vertices[f[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    s = std::max(s, R - n.dot(a));  // the centre is the shape frame's origin
  }
  ASSERT_GT(s, 0.0);
  ASSERT_LT(s, 0.05 * R);  // a sphere mesh, not a bad one
  EXPECT_GT(prim.report.count, 0);
  EXPECT_GT(mesh.report.count, 0);
  // The report sums the springs' force magnitudes; on the sphere each pushes along its radius,
  // tilted from the vertical by at most the patch's edge angle theta, cos theta = (R - d) / R,
  // so the sum is between the push and the push / cos theta.
  for (const Rest* r : {&prim, &mesh}) {
    EXPECT_LT(r->speed_mps, kSettledSpeed_mps);
    const double d = kObstacleTop_m - r->height_m;
    EXPECT_GE(r->report.normal_force_N, kPush_N * (1 - 1e-3));
    EXPECT_LE(r->report.normal_force_N, kPush_N * R / (R - d));
  }
  EXPECT_LE(mesh.height_m, prim.height_m + 2 * kSettled_m) << "s = " << s;
  EXPECT_GE(mesh.height_m, prim.height_m - s - 2 * kSettled_m) << "s = " << s;
  std::printf("sphere rest: primitive %.7f m, mesh %.7f m, deepest face s = %.3g m\n",
              prim.height_m, mesh.height_m, s);
}

}  // namespace
}  // namespace haptictwin
