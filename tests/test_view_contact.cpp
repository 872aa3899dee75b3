// The views and the work cell (issue 20, docs/visual.md): the glTF carries the scene's visuals
// as fixed nodes, the view state carries the engine's bodies_in_contact bits, and the model
// description names the scene. The page's tint and the desktop view's colour are checked in a
// browser and under Xvfb (tests/view_contact_test.sh).
#include <gtest/gtest.h>

#include <assimp/material.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <filesystem>

#include "fault_engine.hpp"
#include "haptictwin/engine/engine_options.hpp"
#include "haptictwin/io/json.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/visual/gltf_export.hpp"
#include "haptictwin/visual/twin_viewer.hpp"
#include "haptictwin/visual/view_state.hpp"
#include "view_scene_support.hpp"

namespace haptictwin {
namespace {

const aiScene* importGlb(Assimp::Importer& importer, const std::vector<std::uint8_t>& glb) {
  const aiScene* scene = importer.ReadFileFromMemory(glb.data(), glb.size(), 0, "glb");
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  return scene;
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (unsigned r = 0; r < 4; ++r) {
    for (unsigned c = 0; c < 4; ++c) out(r, c) = m[r][c];
  }
  return out;
}

// test::tableScene (five visuals of "table", one of "fixture") and a second visual of the
// fixture's link, tilted and half transparent: seven visuals, names counted per link.
Scene sevenVisualScene() {
  Scene scene = test::tableScene(0.5, 0.1);
  Eigen::Isometry3d X_RV = Eigen::Isometry3d::Identity();
  X_RV.translation() = Eigen::Vector3d(-0.3, 0.4, 0.05);
  X_RV.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  scene.visuals.push_back(test::boxVisual("fixture", Eigen::Vector3d(0.05, 0.05, 0.1), X_RV,
                                          Eigen::Vector4f(0.1f, 0.6f, 0.2f, 0.5f)));
  return scene;
}

// Every scene visual is a node "scene_<link>_<k>" under "scene" (a child of "twin" after the
// bodies, identity transform), with its pose in R, its triangles and its colour; the twin's
// nodes are those of the export without a scene.
TEST(ViewContact, TheGltfHoldsTheSceneVisualsAsFixedNodes) {
  const test::ModelWithVisuals panda = test::loadWithVisuals("panda");
  const Scene scene = sevenVisualScene();
  Assimp::Importer importer;
  const aiScene* glb = importGlb(importer, exportGlb(panda.visuals, &scene));
  ASSERT_NE(glb, nullptr);
  EXPECT_EQ(glb->mNumMeshes, panda.visuals.meshes.size() + scene.visuals.size());
  const aiNode* twin = glb->mRootNode->FindNode("twin");
  ASSERT_NE(twin, nullptr);
  ASSERT_EQ(twin->mNumChildren, 9u);  // body_base, body_0 .. body_6, scene
  const aiNode* node = twin->mChildren[8];
  EXPECT_STREQ(node->mName.C_Str(), "scene");
  EXPECT_TRUE(node->mTransformation.IsIdentity());
  ASSERT_EQ(scene.visuals.size(), 7u);
  ASSERT_EQ(node->mNumChildren, 7u);
  const char* names[] = {"scene_table_0", "scene_table_1",   "scene_table_2",  "scene_table_3",
                         "scene_table_4", "scene_fixture_0", "scene_fixture_1"};
  for (std::size_t i = 0; i < 7; ++i) {
    SCOPED_TRACE(names[i]);
    const VisualMesh& v = scene.visuals[i];
    const aiNode* child = node->mChildren[i];
    EXPECT_STREQ(child->mName.C_Str(), names[i]);
    // The glTF stores single-precision floats: 1e-6 m (or -) is a few of their ulps at 1 m.
    EXPECT_LT((toEigen(child->mTransformation) - v.X_BV.matrix()).cwiseAbs().maxCoeff(), 1e-6);
    ASSERT_EQ(child->mNumMeshes, 1u);
    const aiMesh* mesh = glb->mMeshes[child->mMeshes[0]];
    EXPECT_EQ(mesh->mNumFaces, v.indices.size() / 3);
    EXPECT_EQ(mesh->mNumFaces, 12u);
    EXPECT_EQ(mesh->mNumVertices, v.positions.size());
    aiColor4D base;
    ASSERT_EQ(glb->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_BASE_COLOR, base), AI_SUCCESS);
    // Re-imported, the base colour has the alpha back (the last one is half transparent).
    EXPECT_TRUE(Eigen::Vector4f(base.r, base.g, base.b, base.a).isApprox(v.rgba, 1e-5f))
        << base.r << " " << base.g << " " << base.b << " " << base.a;
  }
  // The twin's nodes are untouched by the scene.
  for (unsigned b = 0; b < 8; ++b) {
    EXPECT_EQ(std::string(twin->mChildren[b]->mName.C_Str()),
              b == 0 ? std::string("body_base") : "body_" + std::to_string(b - 1));
  }
  Assimp::Importer plain_importer;
  const aiScene* plain = importGlb(plain_importer, exportGlb(panda.visuals));
  ASSERT_NE(plain, nullptr);
  for (unsigned b = 0; b < 8; ++b) {
    const aiNode* with = twin->mChildren[b];
    const aiNode* without = plain->mRootNode->FindNode(with->mName);
    ASSERT_NE(without, nullptr);
    EXPECT_EQ(with->mNumChildren, without->mNumChildren) << with->mName.C_Str();
  }
}

// Without a scene there is no "scene" node: the browser view of a session without --scene is
// what it was before issue 20.
TEST(ViewContact, WithoutASceneTheGltfHasNoSceneNode) {
  const test::ModelWithVisuals panda = test::loadWithVisuals("panda");
  const std::vector<std::uint8_t> glb = exportGlb(panda.visuals);
  Assimp::Importer importer;
  const aiScene* scene = importGlb(importer, glb);
  ASSERT_NE(scene, nullptr);
  EXPECT_EQ(scene->mRootNode->FindNode("scene"), nullptr);
  EXPECT_EQ(scene->mRootNode->FindNode("twin")->mNumChildren, 8u);
  // An empty scene still has its (empty) node: the page then knows the session has one.
  const Scene empty;
  Assimp::Importer empty_importer;
  const aiScene* with_empty = importGlb(empty_importer, exportGlb(panda.visuals, &empty));
  ASSERT_NE(with_empty, nullptr);
  EXPECT_EQ(with_empty->mRootNode->FindNode("twin")->mNumChildren, 9u);
}

// A scene as loadScene reads it (part A's test cell): every visual is a node under "scene" with
// its pose in R and its triangles, so the browser draws what the file describes.
TEST(ViewContact, ALoadedSceneIsExportedVisualForVisual) {
  const test::ModelWithVisuals panda = test::loadWithVisuals("panda");
  const std::string file = test::testDataPath("contact/cell.urdf");
  const Scene scene =
      loadScene(file, 0.005, {std::filesystem::path(file).parent_path().string(), {}});
  ASSERT_FALSE(scene.visuals.empty());
  Assimp::Importer importer;
  const aiScene* glb = importGlb(importer, exportGlb(panda.visuals, &scene));
  ASSERT_NE(glb, nullptr);
  const aiNode* node = glb->mRootNode->FindNode("scene");
  ASSERT_NE(node, nullptr);
  std::size_t drawn = 0;
  for (const VisualMesh& v : scene.visuals) drawn += v.indices.size() >= 3 ? 1 : 0;
  ASSERT_EQ(node->mNumChildren, drawn);
  std::size_t c = 0;
  for (const VisualMesh& v : scene.visuals) {
    if (v.indices.size() < 3) continue;
    const aiNode* child = node->mChildren[c++];
    SCOPED_TRACE(child->mName.C_Str());
    EXPECT_EQ(std::string(child->mName.C_Str()).rfind("scene_" + v.link + "_", 0), 0u);
    EXPECT_LT((toEigen(child->mTransformation) - v.X_BV.matrix()).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ(glb->mMeshes[child->mMeshes[0]]->mNumFaces, v.indices.size() / 3);
  }
}

TEST(ViewContact, ASceneVisualOffTheBaseIsRefused) {
  const test::ModelWithVisuals panda = test::loadWithVisuals("panda");
  Scene scene = test::tableScene(0.5, 0.1);
  scene.visuals.back().body = 2;
  try {
    exportGlb(panda.visuals, &scene);
    FAIL() << "a scene visual on body 2 was exported";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'fixture' is on body 2"), std::string::npos) << e.what();
  }
}

// fillViewState copies the engine's bodies_in_contact (no allocation: it runs in the loop), and
// the state message carries it as the number "bodies_in_contact" (bit k: the k-th of "bodies").
TEST(ViewContact, TheViewStateCarriesTheEnginesContactBits) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  auto engine = std::make_unique<test::FaultEngine>(
      makeEngine(model, TwinParameters{}, EngineKind::kSimbody));
  test::FaultEngine& fault = *engine;
  Twin twin(model, std::move(engine), TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *model));
  twin.step(1e-3, Vector6d::Zero());
  for (const std::uint32_t bits : {0u, (1u << 0) | (1u << 7), 1u << 5, 0xffffffffu}) {
    SCOPED_TRACE(bits);
    ContactReport report;
    report.count = 1;
    report.bodies_in_contact = bits;
    fault.setContactReport(report);
    ViewState view;
    view.bodies_in_contact = ~bits;
    const std::uint64_t before = getAllocationCount();
    fillViewState(twin, "simulation", view);
    EXPECT_EQ(getAllocationCount() - before, 0u);
    EXPECT_EQ(view.bodies_in_contact, bits);
    const Json frame = Json::parse(toViewJson(*model, view));
    ASSERT_TRUE(frame.at("bodies_in_contact").is_number_unsigned()) << frame.dump();
    EXPECT_EQ(frame.at("bodies_in_contact").get<std::uint64_t>(), bits);
  }
}

// /api/model names the scene (null without one).
TEST(ViewContact, TheModelDescriptionNamesTheScene) {
  const test::ModelWithVisuals panda = test::loadWithVisuals("panda");
  EXPECT_TRUE(Json::parse(makeViewModelJson(panda.model, panda.visuals)).at("scene").is_null());
  const Scene scene = sevenVisualScene();
  const Json model = Json::parse(makeViewModelJson(panda.model, panda.visuals, &scene));
  EXPECT_EQ(model.at("scene").at("file"), scene.source);
  EXPECT_EQ(model.at("scene").at("sha256"), scene.sha256);
  EXPECT_EQ(model.at("scene").at("visuals"), 7);
}

}  // namespace
}  // namespace haptictwin
