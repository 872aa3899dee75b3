// URDF visuals -> triangle meshes on the twin's bodies, and their glTF binary export.
#include <assimp/material.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <assimp/Importer.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "haptictwin/visual/gltf_export.hpp"
#include "haptictwin/visual/visual_model.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {
namespace fs = std::filesystem;

struct Box3 {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// Bounds of the vertices in the visual frame V.
Box3 localBounds(const VisualMesh& mesh) {
  Box3 b;
  for (const Eigen::Vector3f& p : mesh.positions) b.add(p.cast<double>());
  return b;
}

// Signed volume (divergence theorem): positive for a closed mesh wound counter-clockwise seen
// from outside.
double signedVolume(const VisualMesh& mesh) {
  double v = 0.0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

void expectWellFormed(const VisualMesh& mesh) {
  ASSERT_FALSE(mesh.positions.empty()) << mesh.link;
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size()) << mesh.link;
  ASSERT_FALSE(mesh.indices.empty()) << mesh.link;
  ASSERT_EQ(mesh.indices.size() % 3, 0u) << mesh.link;
  for (std::uint32_t i : mesh.indices) ASSERT_LT(i, mesh.positions.size()) << mesh.link;
  for (const Eigen::Vector3f& n : mesh.normals) ASSERT_NEAR(n.norm(), 1.0f, 1e-4f) << mesh.link;
  for (const Eigen::Vector3f& p : mesh.positions) ASSERT_TRUE(p.allFinite()) << mesh.link;
}

const VisualMesh& findMesh(const VisualModel& v, const std::string& link, int k = 0) {
  for (const VisualMesh& m : v.meshes) {
    if (m.link == link && k-- == 0) return m;
  }
  throw std::runtime_error("no visual " + std::to_string(k) + " on link " + link);
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<std::pair<std::string, double>> namedQ(const RobotModel& model,
                                                   const Eigen::VectorXd& q) {
  std::vector<std::pair<std::string, double>> out;
  for (int i = 0; i < model.getNumJoints(); ++i) out.emplace_back(model.getJoint(i).name, q[i]);
  return out;
}

Eigen::Isometry3d bodyPose(const RobotModel& model, const Eigen::VectorXd& q, int body) {
  return body < 0 ? Eigen::Isometry3d::Identity()
                  : model.calcBodyPoses(q)[static_cast<size_t>(body)];
}

// A fresh directory under the tests' temp dir.
fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(test::writeTempFile(".marker", "")).parent_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A two-joint chain whose links carry the given visuals: base -(j1 about z, x + 0.5)- l1
// -(j2 about y, z + 0.3)- l2.
std::string twoJointUrdf(const std::string& base_visuals, const std::string& l1_visuals,
                         const std::string& l2_visuals) {
  return R"(<?xml version="1.0"?>
<robot name="two">
  <material name="blue"><color rgba="0.1 0.2 0.9 1"/></material>
  <link name="base">)" +
         base_visuals + R"(</link>
  <link name="l1">)" +
         l1_visuals + R"(</link>
  <link name="l2">)" +
         l2_visuals + R"(</link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
</robot>)";
}

std::string meshVisual(const std::string& uri, const std::string& extra = "") {
  return "<visual><geometry><mesh filename=\"" + uri + "\"" + extra + "/></geometry></visual>";
}

struct Loaded {
  RobotModel model;
  VisualModel visuals;
};

Loaded loadText(const std::string& urdf, const VisualOptions& options, double scale = 1.0) {
  RobotModel model = loadRobotModelFromString(urdf, "test.urdf", {"", "", scale});
  VisualModel visuals = loadVisualModel(model, urdf, options);
  return {std::move(model), std::move(visuals)};
}

Loaded loadBuiltinFile(const std::string& name, double scale = 0.0) {
  ChainSpec spec = getBuiltinModel(name).chain;
  if (scale > 0.0) spec.scale = scale;
  RobotModel model = loadRobotModel(test::modelPath(name), spec);
  VisualModel visuals =
      loadVisualModel(model, test::readFile(test::modelPath(name)), {test::modelsDir(), {}});
  return {std::move(model), std::move(visuals)};
}

// ---- Built-in models --------------------------------------------------------------------

TEST(VisualModel, BuiltinModelsLoadEveryMeshWithoutWarnings) {
  ASSERT_EQ(test::modelNames(), (std::vector<std::string>{"excavator", "panda", "scara", "ur16e"}));
  for (const std::string& name : test::modelNames()) {
    SCOPED_TRACE(name);
    const Loaded l = loadBuiltinFile(name);
    EXPECT_TRUE(l.visuals.warnings.empty()) << l.visuals.warnings.front();
    EXPECT_EQ(l.visuals.num_bodies, l.model.getNumJoints());
    EXPECT_EQ(l.visuals.meshes.size(), count(test::readFile(test::modelPath(name)), "<visual>"));
    std::map<int, int> per_body;
    for (const VisualMesh& m : l.visuals.meshes) {
      expectWellFormed(m);
      EXPECT_EQ(m.source.rfind("mesh ", 0), 0u) << m.source;
      ++per_body[m.body];
    }
    for (int b = -1; b < l.model.getNumJoints(); ++b) EXPECT_GT(per_body[b], 0) << "body " << b;
    EXPECT_EQ(per_body.size(), static_cast<size_t>(l.model.getNumJoints() + 1));
    // Sorted by body.
    for (size_t i = 1; i < l.visuals.meshes.size(); ++i) {
      EXPECT_LE(l.visuals.meshes[i - 1].body, l.visuals.meshes[i].body);
    }
  }
}

TEST(VisualModel, PandaLinksAreOnTheExpectedBodies) {
  const Loaded l = loadBuiltinFile("panda");
  EXPECT_EQ(findMesh(l.visuals, "panda_link0").body, -1);
  for (int i = 1; i <= 7; ++i) {
    EXPECT_EQ(findMesh(l.visuals, "panda_link" + std::to_string(i)).body, i - 1);
  }
  for (const char* link : {"panda_link8", "panda_hand", "panda_handle"}) {
    EXPECT_EQ(findMesh(l.visuals, link).body, 6) << link;
  }
  const VisualMesh& hand = findMesh(l.visuals, "panda_hand");
  EXPECT_EQ(hand.source, "mesh " + fs::path(test::modelsDir() + "/../meshes/panda/panda_hand.stl")
                                       .lexically_normal()
                                       .string());
  EXPECT_TRUE(hand.rgba.isApprox(Eigen::Vector4f(0.92f, 0.92f, 0.92f, 1.0f)));
  EXPECT_TRUE(
      findMesh(l.visuals, "panda_handle").rgba.isApprox(Eigen::Vector4f(0.95f, 0.55f, 0.1f, 1.0f)));
}

// Every visual's pose in R (body pose * X_BV) is the link's pose composed straight from the URDF
// text, at random configurations, for every built-in model (and the excavator at its 1:10).
TEST(VisualModel, VisualPosesFollowTheLinks) {
  std::mt19937 rng(7);
  for (const std::string& name : test::modelNames()) {
    SCOPED_TRACE(name);
    const Loaded l = loadBuiltinFile(name);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(l.model, rng);
      for (const VisualMesh& m : l.visuals.meshes) {
        const Eigen::Isometry3d X_RV = bodyPose(l.model, q, m.body) * m.X_BV;
        // All built-in visual origins are the identity.
        const Eigen::Isometry3d X_RL =
            test::referenceFk(test::modelPath(name), l.model.getBaseLink(), m.link,
                              l.model.getScale(), namedQ(l.model, q));
        EXPECT_TRUE(X_RV.isApprox(X_RL, 1e-9)) << m.link << "\n"
                                               << X_RV.matrix() << "\n"
                                               << X_RL.matrix();
      }
    }
  }
}

TEST(VisualModel, PandaHandleMeshIsAtTheEndEffector) {
  const Loaded l = loadBuiltinFile("panda");
  const Eigen::VectorXd q = getHomeConfiguration(getBuiltinModel("panda"), l.model);
  const Eigen::Isometry3d X_RE = l.model.calcX_RE(q);
  for (const char* link : {"panda_handle", "panda_hand"}) {
    const VisualMesh& m = findMesh(l.visuals, link);
    const Eigen::Isometry3d X_RV = bodyPose(l.model, q, m.body) * m.X_BV;
    Box3 world;
    for (const Eigen::Vector3f& p : m.positions) world.add(X_RV * p.cast<double>());
    // The handle is a few cm around E; the hand ends 0.1034 m behind it.
    const Eigen::Vector3d nearest = X_RE.translation().cwiseMax(world.lo).cwiseMin(world.hi);
    EXPECT_LT((nearest - X_RE.translation()).norm(),
              std::string(link) == "panda_handle" ? 0.02 : 0.12)
        << link << " bounds " << world.lo.transpose() << " .. " << world.hi.transpose() << ", E at "
        << X_RE.translation().transpose();
    EXPECT_LT((world.hi - world.lo).maxCoeff(), 0.3) << link;
  }
}

TEST(VisualModel, ModelScaleShrinksEveryVertexAndOrigin) {
  const Loaded full = loadBuiltinFile("panda", 1.0);
  const Loaded tenth = loadBuiltinFile("panda", 0.1);
  EXPECT_TRUE(tenth.visuals.warnings.empty());
  ASSERT_EQ(full.visuals.meshes.size(), tenth.visuals.meshes.size());
  for (size_t i = 0; i < full.visuals.meshes.size(); ++i) {
    const VisualMesh& a = full.visuals.meshes[i];
    const VisualMesh& b = tenth.visuals.meshes[i];
    ASSERT_EQ(a.link, b.link);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    EXPECT_TRUE(b.X_BV.linear().isApprox(a.X_BV.linear()));
    EXPECT_TRUE(b.X_BV.translation().isApprox(0.1 * a.X_BV.translation(), 1e-12) ||
                a.X_BV.translation().norm() < 1e-12);
    for (size_t v = 0; v < a.positions.size(); ++v) {
      ASSERT_TRUE(b.positions[v].isApprox(0.1f * a.positions[v], 1e-5f) ||
                  a.positions[v].norm() < 1e-6f)
          << a.link << " vertex " << v;
    }
  }
  // The body poses shrink too, so the whole robot is a 1:10 copy.
  const Eigen::VectorXd q = getHomeConfiguration(getBuiltinModel("panda"), full.model);
  const VisualMesh& a = findMesh(full.visuals, "panda_link4");
  const VisualMesh& b = findMesh(tenth.visuals, "panda_link4");
  const Eigen::Vector3d pa =
      bodyPose(full.model, q, a.body) * a.X_BV * a.positions[5].cast<double>();
  const Eigen::Vector3d pb =
      bodyPose(tenth.model, q, b.body) * b.X_BV * b.positions[5].cast<double>();
  EXPECT_TRUE(pb.isApprox(0.1 * pa, 1e-6));
}

TEST(VisualModel, BuiltinTextWithoutFileResolvesThroughTheSearchPath) {
  for (const std::string& name : listBuiltinModels()) {
    SCOPED_TRACE(name);
    const BuiltinModel builtin = getBuiltinModel(name);
    const RobotModel model = loadBuiltinModel(name);
    const VisualModel none = loadVisualModel(model, builtin.urdf, {});
    EXPECT_EQ(none.warnings.size(), none.meshes.size());
    const VisualModel found = loadVisualModel(model, builtin.urdf, {"", {test::modelsDir()}});
    EXPECT_TRUE(found.warnings.empty()) << found.warnings.front();
    EXPECT_EQ(found.meshes.size(), none.meshes.size());
  }
}

// ---- Primitives -------------------------------------------------------------------------

TEST(VisualModel, PrimitivesHaveExactSizes) {
  const std::string urdf = twoJointUrdf(
      R"(<visual><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
           <geometry><box size="0.1 0.2 0.3"/></geometry><material name="blue"/></visual>)",
      R"(<visual><geometry><cylinder radius="0.05" length="0.4"/></geometry>
           <material name="red"><color rgba="1 0 0 0.5"/></material></visual>
         <visual><origin xyz="0 0 0.2"/><geometry><sphere radius="0.07"/></geometry></visual>)",
      "");
  for (double scale : {1.0, 2.5}) {
    SCOPED_TRACE(scale);
    const Loaded l = loadText(urdf, {}, scale);
    EXPECT_TRUE(l.visuals.warnings.empty());
    ASSERT_EQ(l.visuals.meshes.size(), 3u);
    for (const VisualMesh& m : l.visuals.meshes) expectWellFormed(m);

    const VisualMesh& box = findMesh(l.visuals, "base");
    EXPECT_EQ(box.source, "box");
    EXPECT_EQ(box.body, -1);
    EXPECT_EQ(box.indices.size(), 36u);
    EXPECT_TRUE(localBounds(box).hi.isApprox(scale * Eigen::Vector3d(0.05, 0.1, 0.15), 1e-6));
    EXPECT_TRUE(localBounds(box).lo.isApprox(scale * Eigen::Vector3d(-0.05, -0.1, -0.15), 1e-6));
    EXPECT_NEAR(signedVolume(box), std::pow(scale, 3) * 0.006, 1e-9);
    EXPECT_TRUE(box.X_BV.translation().isApprox(scale * Eigen::Vector3d(0.1, 0.2, 0.3)));
    EXPECT_TRUE(box.X_BV.linear().isApprox(
        Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
    EXPECT_TRUE(box.rgba.isApprox(Eigen::Vector4f(0.1f, 0.2f, 0.9f, 1.0f)));

    const VisualMesh& cyl = findMesh(l.visuals, "l1", 0);
    EXPECT_EQ(cyl.source, "cylinder");
    EXPECT_EQ(cyl.body, 0);
    EXPECT_EQ(cyl.indices.size(), 3u * 4 * 32);
    EXPECT_TRUE(localBounds(cyl).hi.isApprox(scale * Eigen::Vector3d(0.05, 0.05, 0.2), 1e-6));
    EXPECT_TRUE(localBounds(cyl).lo.isApprox(scale * Eigen::Vector3d(-0.05, -0.05, -0.2), 1e-6));
    const double polygon = 0.5 * 32 * 0.05 * 0.05 * std::sin(2 * M_PI / 32);
    const double prism = std::pow(scale, 3) * polygon * 0.4;
    EXPECT_NEAR(signedVolume(cyl), prism, 1e-6 * prism);
    EXPECT_TRUE(cyl.rgba.isApprox(Eigen::Vector4f(1.0f, 0.0f, 0.0f, 0.5f)));

    const VisualMesh& sphere = findMesh(l.visuals, "l1", 1);
    EXPECT_EQ(sphere.source, "sphere");
    EXPECT_EQ(sphere.body, 0);
    EXPECT_EQ(sphere.indices.size(), 3u * 2 * 32 * 15);
    EXPECT_TRUE(localBounds(sphere).hi.isApprox(scale * Eigen::Vector3d::Constant(0.07), 1e-6));
    EXPECT_TRUE(localBounds(sphere).lo.isApprox(scale * Eigen::Vector3d::Constant(-0.07), 1e-6));
    const double ball = 4.0 / 3.0 * M_PI * std::pow(scale * 0.07, 3);
    EXPECT_NEAR(signedVolume(sphere), ball, 0.03 * ball);
    EXPECT_LT(signedVolume(sphere), ball);
    EXPECT_TRUE(sphere.X_BV.translation().isApprox(scale * Eigen::Vector3d(0, 0, 0.2)));
    EXPECT_TRUE(sphere.rgba.isApprox(Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f)));
    // Vertex normals of a sphere point away from its centre.
    for (size_t v = 0; v < sphere.positions.size(); ++v) {
      EXPECT_GT(sphere.normals[v].dot(sphere.positions[v].normalized()), 0.999f);
    }
  }
}

// ---- Problems with one visual -----------------------------------------------------------

void expectStandIn(const VisualMesh& m, const std::string& uri, double scale) {
  expectWellFormed(m);
  EXPECT_EQ(m.source, "stand-in for " + uri);
  EXPECT_TRUE(localBounds(m).hi.isApprox(Eigen::Vector3d::Constant(0.03 * scale), 1e-6));
  EXPECT_TRUE(localBounds(m).lo.isApprox(Eigen::Vector3d::Constant(-0.03 * scale), 1e-6));
}

TEST(VisualModel, MissingMeshGivesOneWarningAndAStandIn) {
  const fs::path dir = tempDir("missing");
  const std::string urdf = twoJointUrdf(
      "", "",
      R"(<visual><origin xyz="0.1 0 0"/><geometry><mesh filename="package://nopkg/m/gone.stl"/></geometry></visual>
                 <visual><geometry><mesh filename="meshes/also_gone.dae"/></geometry></visual>)");
  const Loaded l = loadText(urdf, {dir.string(), {"/nonexistent/a", "/nonexistent/b"}}, 2.0);
  ASSERT_EQ(l.visuals.meshes.size(), 2u);
  ASSERT_EQ(l.visuals.warnings.size(), 2u);
  const std::string& w0 = l.visuals.warnings[0];
  EXPECT_NE(w0.find("'l2'"), std::string::npos) << w0;
  EXPECT_NE(w0.find("package://nopkg/m/gone.stl"), std::string::npos) << w0;
  EXPECT_NE(w0.find("/nonexistent/a/nopkg/m/gone.stl"), std::string::npos) << w0;
  EXPECT_NE(w0.find("/nonexistent/b/m/gone.stl"), std::string::npos) << w0;
  const std::string& w1 = l.visuals.warnings[1];
  EXPECT_NE(w1.find("meshes/also_gone.dae"), std::string::npos) << w1;
  EXPECT_NE(w1.find((dir / "meshes/also_gone.dae").string()), std::string::npos) << w1;
  EXPECT_NE(w1.find("/nonexistent/a/meshes/also_gone.dae"), std::string::npos) << w1;
  const VisualMesh& m = findMesh(l.visuals, "l2", 0);
  expectStandIn(m, "package://nopkg/m/gone.stl", 2.0);
  EXPECT_EQ(m.body, 1);
  EXPECT_TRUE(m.X_BV.translation().isApprox(Eigen::Vector3d(0.2, 0, 0)));
  expectStandIn(findMesh(l.visuals, "l2", 1), "meshes/also_gone.dae", 2.0);
}

TEST(VisualModel, UnreadableMeshGivesOneWarningAndAStandIn) {
  const fs::path dir = tempDir("garbage");
  writeFile(dir / "garbage.stl", "this is not a mesh at all\n\x01\x02\x03 nor anything else\n");
  writeFile(dir / "empty.obj", "# an OBJ file without faces\nv 0 0 0\n");
  const std::string urdf = twoJointUrdf(meshVisual("garbage.stl"),
                                        meshVisual("file://" + (dir / "empty.obj").string()), "");
  const Loaded l = loadText(urdf, {dir.string(), {}});
  ASSERT_EQ(l.visuals.warnings.size(), 2u);
  const std::string& w0 = l.visuals.warnings[0];
  EXPECT_NE(w0.find("'base'"), std::string::npos) << w0;
  EXPECT_NE(w0.find("garbage.stl"), std::string::npos) << w0;
  EXPECT_NE(w0.find("assimp"), std::string::npos) << w0;
  const std::string& w1 = l.visuals.warnings[1];
  EXPECT_NE(w1.find("'l1'"), std::string::npos) << w1;
  EXPECT_NE(w1.find((dir / "empty.obj").string()), std::string::npos) << w1;
  expectStandIn(findMesh(l.visuals, "base"), "garbage.stl", 1.0);
  expectStandIn(findMesh(l.visuals, "l1"), "file://" + (dir / "empty.obj").string(), 1.0);
}

TEST(VisualModel, UnsupportedSchemeAndUndefinedMaterialWarn) {
  const std::string urdf = twoJointUrdf(
      meshVisual("http://example.com/m.stl"),
      R"(<visual><geometry><box size="1 1 1"/></geometry><material name="nowhere"/></visual>)", "");
  const Loaded l = loadText(urdf, {});
  ASSERT_EQ(l.visuals.warnings.size(), 2u);
  EXPECT_NE(l.visuals.warnings[0].find("unsupported URI scheme"), std::string::npos);
  EXPECT_NE(l.visuals.warnings[1].find("'nowhere'"), std::string::npos);
  expectStandIn(findMesh(l.visuals, "base"), "http://example.com/m.stl", 1.0);
  EXPECT_EQ(findMesh(l.visuals, "l1").source, "box");
}

// ---- Mesh files through package:// and the search path -----------------------------------

// A 10 x 20 x 30 cm box authored in centimetres, Z_UP, with its corner at the origin and a node
// transform moving it 5 cm along x.
const char* kCubeDae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-pos">
          <float_array id="cube-pos-array" count="24">0 0 0 10 0 0 10 20 0 0 20 0 0 0 30 10 0 30 10 20 30 0 20 30</float_array>
          <technique_common>
            <accessor source="#cube-pos-array" count="8" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
        <triangles count="12">
          <input semantic="VERTEX" source="#cube-vtx" offset="0"/>
          <p>0 2 1 0 3 2 4 5 6 4 6 7 0 1 5 0 5 4 3 6 2 3 7 6 0 4 7 0 7 3 1 2 6 1 6 5</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="cube-node" name="cube-node">
        <matrix>1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
        <instance_geometry url="#cube"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";

// One triangle (no normals in the file), in metres.
const char* kTriangleObj = "# a triangle\nv 0 0 0\nv 1 0 0\nv 0 2 0\nf 1 2 3\n";

TEST(VisualModel, PackageUrisResolveThroughTheSearchPathAndDaeAndObjLoad) {
  const fs::path root = tempDir("packages");
  writeFile(root / "share" / "mypkg" / "meshes" / "cube.dae", kCubeDae);
  writeFile(root / "flat" / "meshes" / "tri.obj", kTriangleObj);
  const std::string urdf = twoJointUrdf(meshVisual("package://mypkg/meshes/cube.dae"),
                                        meshVisual("package://otherpkg/meshes/tri.obj"), "");
  // cube.dae as <dir>/pkg/rest, tri.obj as <dir>/rest (a directory that is the package).
  const Loaded l = loadText(
      urdf,
      {"", {(root / "nothing").string(), (root / "share").string(), (root / "flat").string()}});
  EXPECT_TRUE(l.visuals.warnings.empty()) << l.visuals.warnings.front();
  const VisualMesh& cube = findMesh(l.visuals, "base");
  expectWellFormed(cube);
  EXPECT_EQ(cube.source, "mesh " + (root / "share/mypkg/meshes/cube.dae").string());
  EXPECT_EQ(cube.indices.size(), 36u);
  EXPECT_EQ(cube.positions.size(), 24u);  // flat normals: 4 vertices per face
  // Unit applied (cm -> m), node transform applied, up axis kept (z stays z).
  EXPECT_TRUE(localBounds(cube).lo.isApprox(Eigen::Vector3d(0.05, 0, 0), 1e-6))
      << localBounds(cube).lo.transpose();
  EXPECT_TRUE(localBounds(cube).hi.isApprox(Eigen::Vector3d(0.15, 0.2, 0.3), 1e-6))
      << localBounds(cube).hi.transpose();
  EXPECT_NEAR(signedVolume(cube), 0.006, 1e-8);

  const VisualMesh& tri = findMesh(l.visuals, "l1");
  expectWellFormed(tri);
  EXPECT_EQ(tri.source, "mesh " + (root / "flat/meshes/tri.obj").string());
  EXPECT_EQ(tri.indices.size(), 3u);
  EXPECT_TRUE(localBounds(tri).hi.isApprox(Eigen::Vector3d(1, 2, 0), 1e-6));
  for (const Eigen::Vector3f& n : tri.normals) EXPECT_TRUE(n.isApprox(Eigen::Vector3f::UnitZ()));
}

TEST(VisualModel, PackageUrisFindTheUrdfsOwnPackageWithoutASearchPath) {
  const fs::path root = tempDir("own_package");
  writeFile(root / "ws" / "src" / "my_robot" / "meshes" / "tri.obj", kTriangleObj);
  writeFile(root / "ws" / "src" / "tools_pkg" / "tri.obj", kTriangleObj);
  const std::string urdf = twoJointUrdf(meshVisual("package://my_robot/meshes/tri.obj"),
                                        meshVisual("package://tools_pkg/tri.obj"), "");
  // The URDF sits in my_robot/urdf: its own package is an ancestor, tools_pkg a sibling of it.
  const Loaded l = loadText(urdf, {(root / "ws/src/my_robot/urdf").string(), {}});
  EXPECT_TRUE(l.visuals.warnings.empty()) << l.visuals.warnings.front();
  EXPECT_EQ(findMesh(l.visuals, "base").source,
            "mesh " + (root / "ws/src/my_robot/meshes/tri.obj").string());
  EXPECT_EQ(findMesh(l.visuals, "l1").source,
            "mesh " + (root / "ws/src/tools_pkg/tri.obj").string());
}

TEST(VisualModel, RelativeUrisTryTheUrdfDirectoryThenTheSearchPath) {
  const fs::path root = tempDir("relative");
  writeFile(root / "robot" / "urdf" / "here.obj", kTriangleObj);
  writeFile(root / "elsewhere" / "meshes" / "there.dae", kCubeDae);
  writeFile(root / "robot" / "meshes" / "there.dae", "garbage that must not be read");
  // "../meshes/there.dae" next to the URDF is garbage: the URDF directory wins, so it warns;
  // "meshes/there.dae" is not next to the URDF and is found in the search path.
  const std::string urdf =
      twoJointUrdf(meshVisual("here.obj"), meshVisual("meshes/there.dae"),
                   meshVisual("file://here.obj") + meshVisual("../meshes/there.dae"));
  const Loaded l =
      loadText(urdf, {(root / "robot" / "urdf").string(), {(root / "elsewhere").string()}});
  EXPECT_EQ(findMesh(l.visuals, "base").source, "mesh " + (root / "robot/urdf/here.obj").string());
  EXPECT_EQ(findMesh(l.visuals, "l1").source,
            "mesh " + (root / "elsewhere/meshes/there.dae").string());
  EXPECT_EQ(findMesh(l.visuals, "l2", 0).source, "mesh " + (root / "robot/urdf/here.obj").string());
  ASSERT_EQ(l.visuals.warnings.size(), 1u);
  EXPECT_NE(l.visuals.warnings[0].find((root / "robot/meshes/there.dae").string()),
            std::string::npos)
      << l.visuals.warnings[0];
}

TEST(VisualModel, MeshScaleAppliesPerAxisWithTheModelScale) {
  const fs::path root = tempDir("mesh_scale");
  writeFile(root / "cube.dae", kCubeDae);
  const std::string urdf =
      twoJointUrdf(meshVisual("cube.dae", " scale=\"2 3 4\""),
                   meshVisual("cube.dae", " scale=\"-1 1 1\""), meshVisual("cube.dae"));
  const Loaded l = loadText(urdf, {root.string(), {}}, 0.5);
  EXPECT_TRUE(l.visuals.warnings.empty());
  const VisualMesh& a = findMesh(l.visuals, "base");
  EXPECT_TRUE(localBounds(a).lo.isApprox(0.5 * Eigen::Vector3d(0.1, 0, 0), 1e-6));
  EXPECT_TRUE(localBounds(a).hi.isApprox(0.5 * Eigen::Vector3d(0.3, 0.6, 1.2), 1e-6));
  EXPECT_NEAR(signedVolume(a), 0.125 * 24 * 0.006, 1e-8);
  for (size_t v = 0; v < a.positions.size(); ++v) {
    // Box normals stay axis-aligned and unit under a non-uniform scale.
    EXPECT_NEAR(a.normals[v].cwiseAbs().maxCoeff(), 1.0f, 1e-5f);
  }
  // A mirroring scale keeps the mesh outward-facing.
  const VisualMesh& b = findMesh(l.visuals, "l1");
  EXPECT_TRUE(localBounds(b).lo.isApprox(0.5 * Eigen::Vector3d(-0.15, 0, 0), 1e-6));
  EXPECT_NEAR(signedVolume(b), 0.125 * 0.006, 1e-8);
  const VisualMesh& c = findMesh(l.visuals, "l2");
  EXPECT_TRUE(localBounds(c).hi.isApprox(0.5 * Eigen::Vector3d(0.15, 0.2, 0.3), 1e-6));
}

// ---- Which body a link belongs to -------------------------------------------------------

TEST(VisualModel, SideBranchesAndUpstreamLinksAreRigidOnTheirBody) {
  // world -(fixed)- base -(j1)- l1 -(fixed)- l1b -(j2)- l2 -(fixed)- tool -(fixed)- past_tip
  //                 base -(wheel, continuous)- wheel          l2 -(finger, prismatic)- finger
  // Chain: base -> tool.
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="branches">
  <link name="world"><visual><geometry><sphere radius="0.1"/></geometry></visual></link>
  <link name="base"><visual><geometry><sphere radius="0.1"/></geometry></visual></link>
  <link name="wheel"><visual><origin xyz="0 0 0.01"/><geometry><sphere radius="0.1"/></geometry></visual></link>
  <link name="l1"/>
  <link name="l1b"><visual><geometry><sphere radius="0.1"/></geometry></visual></link>
  <link name="l2"/>
  <link name="finger"><visual><geometry><box size="0.01 0.01 0.01"/></geometry></visual></link>
  <link name="tool"><visual><geometry><sphere radius="0.1"/></geometry></visual></link>
  <link name="past_tip"><visual><geometry><sphere radius="0.1"/></geometry></visual></link>
  <joint name="w" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0 0 1" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="wheel" type="continuous"><parent link="base"/><child link="wheel"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="f1" type="fixed"><parent link="l1"/><child link="l1b"/><origin xyz="0.4 0 0"/></joint>
  <joint name="j2" type="revolute"><parent link="l1b"/><child link="l2"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="finger" type="prismatic"><parent link="l2"/><child link="finger"/>
    <origin xyz="0.05 0.02 0"/><axis xyz="0 1 0"/><limit lower="0.01" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.2 0 0"/></joint>
  <joint name="p" type="fixed"><parent link="tool"/><child link="past_tip"/><origin xyz="0 0 0.1"/></joint>
</robot>)";
  const double s = 2.0;
  const RobotModel model = loadRobotModelFromString(urdf, "branches.urdf", {"base", "tool", s});
  const VisualModel v = loadVisualModel(model, urdf, {});
  EXPECT_TRUE(v.warnings.empty());
  ASSERT_EQ(v.meshes.size(), 7u);
  auto expectAt = [&](const std::string& link, int body, const Eigen::Vector3d& p) {
    const VisualMesh& m = findMesh(v, link);
    EXPECT_EQ(m.body, body) << link;
    EXPECT_TRUE(m.X_BV.translation().isApprox(s * p, 1e-12) ||
                (p.norm() == 0 && m.X_BV.translation().norm() < 1e-12))
        << link << ": " << m.X_BV.translation().transpose();
  };
  expectAt("base", -1, Eigen::Vector3d::Zero());
  // Upstream of the base: world is at the inverse of base's pose in it.
  expectAt("world", -1, Eigen::Vector3d(0, 0, -1));
  EXPECT_TRUE(
      findMesh(v, "world")
          .X_BV.linear()
          .isApprox(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
  expectAt("wheel", -1, Eigen::Vector3d(0.3, 0, 0.01));
  expectAt("l1b", 0, Eigen::Vector3d(0.4, 0, 0));
  expectAt("finger", 1, Eigen::Vector3d(0.05, 0.02, 0));  // at q = 0, outside its limits
  expectAt("tool", 1, Eigen::Vector3d(0.2, 0, 0));
  expectAt("past_tip", 1, Eigen::Vector3d(0.2, 0, 0.1));
}

TEST(VisualModel, InvalidOrMismatchedUrdfThrows) {
  const std::string urdf = twoJointUrdf("", "", "");
  const RobotModel model = loadRobotModelFromString(urdf, "two.urdf");
  EXPECT_THROW(loadVisualModel(model, "<robot name='x'><link name='a'>", {}), ModelError);
  EXPECT_THROW(loadVisualModel(model, "not xml at all", {}), ModelError);
  const RobotModel panda = loadBuiltinModel("panda");
  EXPECT_THROW(loadVisualModel(panda, urdf, {}), ModelError);
}

TEST(VisualModel, DefaultSearchPathStartsWithTheEnvironment) {
  const char* old = std::getenv("HAPTICTWIN_MESH_PATH");
  const std::string saved = old ? old : "";
  ::setenv("HAPTICTWIN_MESH_PATH", "/a/meshes::/b", 1);
  const std::vector<std::string> path = defaultMeshSearchPath();
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path[0], "/a/meshes");
  EXPECT_EQ(path[1], "/b");
  ::unsetenv("HAPTICTWIN_MESH_PATH");
  const std::vector<std::string> compiled = defaultMeshSearchPath();
  EXPECT_EQ(compiled.size() + 2, path.size());
  for (const std::string& dir : compiled) EXPECT_FALSE(dir.empty());
  if (old) ::setenv("HAPTICTWIN_MESH_PATH", saved.c_str(), 1);
}

// Real-world URDFs (../shared/urdf-corpus): their package:// meshes are not there, so every
// mesh is a stand-in with one warning; nothing throws.
TEST(VisualModel, CorpusChainsLoadWithStandIns) {
  const std::string shared = test::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is not there";
  int chains = 0;
  for (const test::ChainCase& c : test::allChains()) {
    if (c.label.rfind("corpus_", 0) != 0) continue;
    SCOPED_TRACE(c.label);
    ++chains;
    const RobotModel model = test::loadChain(c);
    const std::string text = test::readFile(c.path);
    const VisualModel v =
        loadVisualModel(model, text, {fs::path(c.path).parent_path().string(), {}});
    EXPECT_LE(v.warnings.size(), v.meshes.size());
    size_t stand_ins = 0;
    for (const VisualMesh& m : v.meshes) {
      expectWellFormed(m);
      EXPECT_GE(m.body, -1);
      EXPECT_LT(m.body, model.getNumJoints());
      if (m.source.rfind("stand-in for ", 0) == 0) ++stand_ins;
    }
    EXPECT_LE(stand_ins, v.warnings.size());
    EXPECT_FALSE(exportGlb(v).empty());
  }
  EXPECT_GT(chains, 0);
}

// ---- glTF binary ------------------------------------------------------------------------

std::uint32_t readU32(const std::vector<std::uint8_t>& bytes, size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

const aiScene* importGlb(Assimp::Importer& importer, const std::vector<std::uint8_t>& glb) {
  const aiScene* scene = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  return scene;
}

TEST(GltfExport, PandaRoundTripsThroughAssimp) {
  const Loaded l = loadBuiltinFile("panda");
  const std::vector<std::uint8_t> glb = exportGlb(l.visuals);
  ASSERT_GT(glb.size(), 12u);
  EXPECT_EQ(std::string(glb.begin(), glb.begin() + 4), "glTF");
  EXPECT_EQ(readU32(glb, 4), 2u);
  EXPECT_EQ(readU32(glb, 8), glb.size());

  Assimp::Importer importer;
  const aiScene* scene = importGlb(importer, glb);
  ASSERT_NE(scene, nullptr);
  size_t vertices = 0, triangles = 0, expect_vertices = 0, expect_triangles = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
    vertices += scene->mMeshes[i]->mNumVertices;
    triangles += scene->mMeshes[i]->mNumFaces;
  }
  for (const VisualMesh& m : l.visuals.meshes) {
    expect_vertices += m.positions.size();
    expect_triangles += m.indices.size() / 3;
  }
  EXPECT_EQ(scene->mNumMeshes, l.visuals.meshes.size());
  EXPECT_EQ(vertices, expect_vertices);
  EXPECT_EQ(triangles, expect_triangles);

  const aiNode* twin = scene->mRootNode->FindNode("twin");
  ASSERT_NE(twin, nullptr);
  ASSERT_EQ(twin->mNumChildren, 8u);
  EXPECT_STREQ(twin->mChildren[0]->mName.C_Str(), "body_base");
  for (unsigned b = 0; b < 7; ++b) {
    EXPECT_EQ(std::string(twin->mChildren[b + 1]->mName.C_Str()), "body_" + std::to_string(b));
    EXPECT_TRUE(twin->mChildren[b + 1]->mTransformation.IsIdentity());
  }
  // Visual nodes: under their body, with X_BV, and the URDF colour as base colour.
  for (const char* link : {"panda_link0", "panda_link3", "panda_hand", "panda_handle"}) {
    const VisualMesh& m = findMesh(l.visuals, link);
    const aiNode* node = scene->mRootNode->FindNode((std::string(link) + "_0").c_str());
    ASSERT_NE(node, nullptr) << link;
    const std::string body = m.body < 0 ? "body_base" : "body_" + std::to_string(m.body);
    EXPECT_EQ(std::string(node->mParent->mName.C_Str()), body) << link;
    ASSERT_EQ(node->mNumMeshes, 1u);
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[0]];
    EXPECT_EQ(mesh->mNumVertices, m.positions.size()) << link;
    aiColor4D base;
    ASSERT_EQ(scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_BASE_COLOR, base), AI_SUCCESS);
    EXPECT_TRUE(Eigen::Vector4f(base.r, base.g, base.b, base.a).isApprox(m.rgba, 1e-5f)) << link;
  }
}

TEST(GltfExport, KeepsTransformsColoursAndTransparency) {
  const std::string urdf = twoJointUrdf(
      R"(<visual><origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 1.1"/>
           <geometry><box size="0.1 0.2 0.3"/></geometry><material name="blue"/></visual>)",
      R"(<visual><geometry><cylinder radius="0.05" length="0.4"/></geometry>
           <material name="red"><color rgba="1 0 0 0.5"/></material></visual>
         <visual><origin xyz="0 0 0.2"/><geometry><sphere radius="0.07"/></geometry></visual>)",
      meshVisual("package://gone/x.stl"));
  const Loaded l = loadText(urdf, {});
  ASSERT_EQ(l.visuals.warnings.size(), 1u);
  const std::vector<std::uint8_t> glb = exportGlb(l.visuals);
  Assimp::Importer importer;
  const aiScene* scene = importGlb(importer, glb);
  ASSERT_NE(scene, nullptr);
  for (const char* body : {"body_base", "body_0", "body_1"}) {
    EXPECT_NE(scene->mRootNode->FindNode(body), nullptr) << body;
  }
  struct Expect {
    const char* node;
    const char* parent;
    const VisualMesh* mesh;
  };
  const Expect expects[] = {{"base_0", "body_base", &findMesh(l.visuals, "base")},
                            {"l1_0", "body_0", &findMesh(l.visuals, "l1", 0)},
                            {"l1_1", "body_0", &findMesh(l.visuals, "l1", 1)},
                            {"l2_0", "body_1", &findMesh(l.visuals, "l2")}};
  for (const Expect& e : expects) {
    const aiNode* node = scene->mRootNode->FindNode(e.node);
    ASSERT_NE(node, nullptr) << e.node;
    EXPECT_STREQ(node->mParent->mName.C_Str(), e.parent);
    Eigen::Matrix4d X;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) X(r, c) = node->mTransformation[r][c];
    }
    EXPECT_TRUE(X.isApprox(e.mesh->X_BV.matrix(), 1e-6)) << e.node << "\n" << X;
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[0]];
    EXPECT_EQ(mesh->mNumVertices, e.mesh->positions.size()) << e.node;
    EXPECT_EQ(mesh->mNumFaces, e.mesh->indices.size() / 3) << e.node;
    const aiMaterial* material = scene->mMaterials[mesh->mMaterialIndex];
    aiColor4D base;
    ASSERT_EQ(material->Get(AI_MATKEY_BASE_COLOR, base), AI_SUCCESS);
    EXPECT_TRUE(Eigen::Vector4f(base.r, base.g, base.b, base.a).isApprox(e.mesh->rgba, 1e-5f))
        << e.node << ": " << base.r << " " << base.g << " " << base.b << " " << base.a;
    // Vertices in the visual frame.
    Box3 b;
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      b.add(Eigen::Vector3d(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z));
    }
    EXPECT_TRUE(b.hi.isApprox(localBounds(*e.mesh).hi, 1e-6)) << e.node;
  }
  // The glTF JSON chunk says the half-transparent material blends.
  const std::string json(glb.begin() + 20, glb.begin() + 20 + readU32(glb, 12));
  EXPECT_NE(json.find("\"BLEND\""), std::string::npos);
}

TEST(GltfExport, EmptyModelExportsBodyNodes) {
  VisualModel empty;
  empty.num_bodies = 2;
  const std::vector<std::uint8_t> glb = exportGlb(empty);
  Assimp::Importer importer;
  const aiScene* scene = importGlb(importer, glb);
  ASSERT_NE(scene, nullptr);
  EXPECT_NE(scene->mRootNode->FindNode("body_base"), nullptr);
  EXPECT_NE(scene->mRootNode->FindNode("body_1"), nullptr);
  VisualMesh wrong;
  wrong.body = 2;
  empty.meshes.push_back(wrong);
  EXPECT_THROW(exportGlb(empty), std::runtime_error);
}

// A URDF (or scene) given by a bare file name has its meshes beside it in the working
// directory: an empty urdf_dir would skip that directory and look only in the search path.
TEST(VisualModel, UrdfDirOfABareFileNameIsTheWorkingDirectory) {
  EXPECT_EQ(urdfDirOf("cell.urdf"), ".");
  EXPECT_EQ(urdfDirOf("cells/cell.urdf"), "cells");
  EXPECT_EQ(urdfDirOf("/abs/cell.urdf"), "/abs");
}

}  // namespace
}  // namespace haptictwin
