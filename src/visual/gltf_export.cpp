#include "haptictwin/visual/gltf_export.hpp"

#include <assimp/material.h>
#include <assimp/scene.h>
#include <assimp/Exporter.hpp>

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "haptictwin/contact/scene.hpp"

namespace haptictwin {
namespace {

aiMatrix4x4 toAi(const Eigen::Isometry3d& X) {
  const Eigen::Matrix4d& m = X.matrix();
  aiMatrix4x4 out;
  for (unsigned r = 0; r < 4; ++r) {
    for (unsigned c = 0; c < 4; ++c) out[r][c] = static_cast<ai_real>(m(r, c));
  }
  return out;
}

// A new[] array of `n` pointers (assimp's scene destructor deletes these with delete[]).
template <typename T>
T** newArray(size_t n) {
  T** a = new T*[n];
  for (size_t i = 0; i < n; ++i) a[i] = nullptr;
  return a;
}

aiMesh* toAiMesh(const VisualMesh& v, const std::string& name, unsigned material) {
  auto mesh = std::make_unique<aiMesh>();
  mesh->mName = aiString(name);
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  mesh->mMaterialIndex = material;
  mesh->mNumVertices = static_cast<unsigned>(v.positions.size());
  mesh->mVertices = new aiVector3D[mesh->mNumVertices];
  mesh->mNormals = new aiVector3D[mesh->mNumVertices];
  for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
    const Eigen::Vector3f& p = v.positions[i];
    mesh->mVertices[i] = aiVector3D(p.x(), p.y(), p.z());
    const Eigen::Vector3f n =
        i < v.normals.size() ? v.normals[i] : Eigen::Vector3f(Eigen::Vector3f::UnitZ());
    mesh->mNormals[i] = aiVector3D(n.x(), n.y(), n.z());
  }
  mesh->mNumFaces = static_cast<unsigned>(v.indices.size() / 3);
  mesh->mFaces = new aiFace[mesh->mNumFaces];
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    aiFace& face = mesh->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (unsigned k = 0; k < 3; ++k) {
      const std::uint32_t index = v.indices[3 * f + k];
      if (index >= mesh->mNumVertices) {
        throw std::runtime_error("exportGlb: visual '" + name + "' has index " +
                                 std::to_string(index) + " >= its " +
                                 std::to_string(mesh->mNumVertices) + " vertices");
      }
      face.mIndices[k] = index;
    }
  }
  return mesh.release();
}

aiMaterial* toAiMaterial(const Eigen::Vector4f& rgba, const std::string& name) {
  auto material = std::make_unique<aiMaterial>();
  const aiString ai_name(name);
  material->AddProperty(&ai_name, AI_MATKEY_NAME);
  const aiColor4D diffuse(rgba[0], rgba[1], rgba[2], rgba[3]);
  material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
  // glTF2's exporter multiplies the base colour's alpha by AI_MATKEY_OPACITY (and switches to
  // BLEND) when the opacity is < 1: keep the alpha in one of the two only.
  const bool transparent = rgba[3] < 1.0f;
  const aiColor4D base(rgba[0], rgba[1], rgba[2], transparent ? 1.0f : rgba[3]);
  material->AddProperty(&base, 1, AI_MATKEY_BASE_COLOR);
  if (transparent) {
    const float opacity = rgba[3];
    material->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
  }
  const float metallic = 0.0f, roughness = 0.6f;
  material->AddProperty(&metallic, 1, AI_MATKEY_METALLIC_FACTOR);
  material->AddProperty(&roughness, 1, AI_MATKEY_ROUGHNESS_FACTOR);
  return material.release();
}

// The children of `parent` named names[i] for i in `mine`, each with its visual's X_BV and mesh.
void addVisualNodes(aiNode* parent, const std::vector<size_t>& mine,
                    const std::vector<const VisualMesh*>& kept,
                    const std::vector<std::string>& names) {
  if (mine.empty()) return;
  parent->mNumChildren = static_cast<unsigned>(mine.size());
  parent->mChildren = newArray<aiNode>(mine.size());
  for (size_t c = 0; c < mine.size(); ++c) {
    auto* node = new aiNode(names[mine[c]]);
    node->mParent = parent;
    node->mTransformation = toAi(kept[mine[c]]->X_BV);
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(mine[c])};
    parent->mChildren[c] = node;
  }
}

}  // namespace

std::vector<std::uint8_t> exportGlb(const VisualModel& visuals, const Scene* scene) {
  // Visuals to export, their node/mesh names ("<link>_<k>", "scene_<link>_<k>") and their
  // parents: the body index, or kSceneNode.
  constexpr int kSceneNode = -2;
  std::vector<const VisualMesh*> kept;
  std::vector<std::string> names;
  std::vector<int> parents;
  std::map<std::string, int> per_link, per_scene_link;
  for (const VisualMesh& v : visuals.meshes) {
    if (v.body < -1 || v.body >= visuals.num_bodies) {
      throw std::runtime_error("exportGlb: visual of link '" + v.link + "' is on body " +
                               std::to_string(v.body) + ", outside -1 .. " +
                               std::to_string(visuals.num_bodies - 1));
    }
    const int k = per_link[v.link]++;
    if (v.indices.size() < 3 || v.positions.empty()) continue;
    kept.push_back(&v);
    names.push_back(v.link + "_" + std::to_string(k));
    parents.push_back(v.body);
  }
  const size_t num_scene_visuals = scene ? scene->visuals.size() : 0;
  for (size_t i = 0; i < num_scene_visuals; ++i) {
    const VisualMesh& v = scene->visuals[i];
    if (v.body != -1) {
      throw std::runtime_error("exportGlb: scene visual of link '" + v.link + "' is on body " +
                               std::to_string(v.body) + ", not on the fixed base (-1)");
    }
    const int k = per_scene_link[v.link]++;
    if (v.indices.size() < 3 || v.positions.empty()) continue;
    kept.push_back(&v);
    names.push_back("scene_" + v.link + "_" + std::to_string(k));
    parents.push_back(kSceneNode);
  }

  auto out = std::make_unique<aiScene>();
  out->mRootNode = new aiNode("twin");
  // At least one material: the glTF exporter expects every scene to have one.
  out->mNumMaterials = static_cast<unsigned>(std::max<size_t>(kept.size(), 1));
  out->mMaterials = newArray<aiMaterial>(out->mNumMaterials);
  if (kept.empty()) {
    out->mMaterials[0] = toAiMaterial(Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f), "default");
  }
  out->mNumMeshes = static_cast<unsigned>(kept.size());
  out->mMeshes = newArray<aiMesh>(out->mNumMeshes);
  for (size_t i = 0; i < kept.size(); ++i) {
    out->mMaterials[i] = toAiMaterial(kept[i]->rgba, names[i]);
    out->mMeshes[i] = toAiMesh(*kept[i], names[i], static_cast<unsigned>(i));
  }

  // Body nodes body_base, body_0 .. body_<n-1>, each with its visuals' nodes, then "scene".
  aiNode* root = out->mRootNode;
  const int num_bodies = std::max(visuals.num_bodies, 0);
  root->mNumChildren = static_cast<unsigned>(num_bodies + 1 + (scene ? 1 : 0));
  root->mChildren = newArray<aiNode>(root->mNumChildren);
  const auto children_of = [&](int parent) {
    std::vector<size_t> mine;
    for (size_t i = 0; i < kept.size(); ++i) {
      if (parents[i] == parent) mine.push_back(i);
    }
    return mine;
  };
  for (int b = -1; b < num_bodies; ++b) {
    auto* body = new aiNode(b < 0 ? std::string("body_base") : "body_" + std::to_string(b));
    body->mParent = root;
    root->mChildren[b + 1] = body;
    addVisualNodes(body, children_of(b), kept, names);
  }
  if (scene) {
    auto* node = new aiNode("scene");
    node->mParent = root;
    root->mChildren[num_bodies + 1] = node;
    addVisualNodes(node, children_of(kSceneNode), kept, names);
  }

  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(out.get(), "glb2");
  if (blob == nullptr) {
    throw std::runtime_error(std::string("exportGlb: assimp cannot export glTF binary: ") +
                             exporter.GetErrorString());
  }
  const auto* data = static_cast<const std::uint8_t*>(blob->data);
  return std::vector<std::uint8_t>(data, data + blob->size);
}

}  // namespace haptictwin
