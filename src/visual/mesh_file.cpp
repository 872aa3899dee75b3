#include "mesh_file.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <map>
#include <system_error>

namespace haptictwin::detail {
namespace {
namespace fs = std::filesystem;

void addTriangle(VisualMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// The settings that fix a mesh's unit and axes, the same for drawing and for contact: URDF
// meshes keep their own axes (as in RViz and Gazebo); the unit is applied. Points and lines
// are dropped (SortByPType).
void setUnitsAndAxes(Assimp::Importer& importer) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

// The scene, or nullptr with `problem` set.
const aiScene* readScene(Assimp::Importer& importer, const std::string& path, unsigned flags,
                         std::string& problem) {
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, flags);
  } catch (const std::exception& e) {
    problem = std::string("assimp failed: ") + e.what();
    return nullptr;
  }
  if (scene == nullptr) {
    const std::string error = importer.GetErrorString();
    problem = "assimp cannot read it: " + (error.empty() ? std::string("unknown error") : error);
  }
  return scene;
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

MeshUriResolution resolveMeshUri(const std::string& uri, const VisualOptions& options) {
  MeshUriResolution r;
  std::vector<fs::path> candidates;
  auto relative = [&](const std::string& rel) {
    if (!options.urdf_dir.empty()) candidates.push_back(fs::path(options.urdf_dir) / rel);
    for (const std::string& dir : options.search_path) candidates.push_back(fs::path(dir) / rel);
  };
  std::string lower = uri.substr(0, std::min<size_t>(uri.size(), 10));
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (startsWith(lower, "package://") || startsWith(lower, "model://")) {
    const std::string rest = uri.substr(uri.find("://") + 3);
    const size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
      r.problem = "malformed URI (expected package://<package>/<path>)";
      return r;
    }
    const std::string pkg = rest.substr(0, slash), file = rest.substr(slash + 1);
    for (const std::string& dir : options.search_path) {
      candidates.push_back(fs::path(dir) / pkg / file);
      candidates.push_back(fs::path(dir) / file);
    }
    // Then the URDF's own package, as ROS lays it out: an ancestor directory named <pkg>
    // (<pkg>/urdf/robot.urdf next to <pkg>/meshes/...), or <pkg> beside an ancestor (a
    // workspace's src/<pkg>).
    if (!options.urdf_dir.empty()) {
      std::error_code ec;
      fs::path dir = fs::absolute(options.urdf_dir, ec).lexically_normal();
      for (int depth = 0; depth < 8 && !dir.empty(); ++depth) {
        if (dir.filename() == pkg) candidates.push_back(dir / file);
        candidates.push_back(dir / pkg / file);
        if (dir == dir.parent_path()) break;
        dir = dir.parent_path();
      }
    }
    if (candidates.empty()) r.problem = "the mesh search path is empty";
  } else if (startsWith(lower, "file://")) {
    const std::string p = uri.substr(7);
    if (fs::path(p).is_absolute()) {
      candidates.push_back(p);
    } else {
      relative(p);
    }
  } else if (uri.find("://") != std::string::npos) {
    r.problem = "unsupported URI scheme (only package://, model://, file:// and paths)";
    return r;
  } else if (fs::path(uri).is_absolute()) {
    candidates.push_back(uri);
  } else {
    relative(uri);
    if (candidates.empty()) r.problem = "relative URI with no URDF directory and no search path";
  }
  for (const fs::path& c : candidates) {
    const std::string s = c.lexically_normal().string();
    r.tried.push_back(s);
    if (r.path.empty() && isFile(c)) r.path = s;
  }
  return r;
}

std::string joinTriedPaths(const std::vector<std::string>& tried) {
  std::string out;
  for (size_t i = 0; i < tried.size(); ++i) out += (i ? ", " : "") + tried[i];
  return out;
}

std::string readVisualMeshFile(const std::string& path, const Eigen::Vector3d& scale,
                               VisualMesh& mesh) {
  Assimp::Importer importer;
  setUnitsAndAxes(importer);
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, 60.0f);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_GenSmoothNormals | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType;
  std::string problem;
  const aiScene* scene = readScene(importer, path, flags, problem);
  if (scene == nullptr) return problem;
  const Eigen::Vector3f s = scale.cast<float>();
  const Eigen::Vector3f inv_s(s.x() != 0 ? 1.0f / s.x() : 0.0f, s.y() != 0 ? 1.0f / s.y() : 0.0f,
                              s.z() != 0 ? 1.0f / s.z() : 0.0f);
  const bool mirrored = s.x() * s.y() * s.z() < 0.0f;
  std::size_t faces = 0;  // bounded before anything is copied: a drawing must not exhaust memory
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    if (scene->mMeshes[m] != nullptr) faces += scene->mMeshes[m]->mNumFaces;
  }
  if (faces > kMaxVisualMeshTriangles) {
    return "it has " + std::to_string(faces) + " faces, more than " +
           std::to_string(kMaxVisualMeshTriangles) +
           " (kMaxVisualMeshTriangles): decimate it for drawing";
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (am == nullptr || am->mVertices == nullptr) continue;
    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    size_t first_index = mesh.indices.size();
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      bool ok = true;
      for (int k = 0; k < 3; ++k) ok = ok && face.mIndices[k] < am->mNumVertices;
      if (!ok) continue;
      addTriangle(mesh, base + face.mIndices[0], base + face.mIndices[mirrored ? 2 : 1],
                  base + face.mIndices[mirrored ? 1 : 2]);
    }
    if (mesh.indices.size() == first_index) continue;  // nothing drawable in this mesh
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.positions.push_back(Eigen::Vector3f(p.x, p.y, p.z).cwiseProduct(s));
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      if (am->mNormals != nullptr) {
        const aiVector3D& an = am->mNormals[v];
        // Normals transform with the inverse transpose of the (diagonal) scale.
        n = Eigen::Vector3f(an.x, an.y, an.z).cwiseProduct(inv_s);
      }
      mesh.normals.push_back(n);
    }
  }
  if (mesh.indices.empty()) return "it has no triangles";
  // Unit normals; where the file gave none (or a degenerate one), the area-weighted average of
  // the adjacent faces.
  std::vector<Eigen::Vector3f> face_sum(mesh.positions.size(), Eigen::Vector3f::Zero());
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f& a = mesh.positions[mesh.indices[t]];
    const Eigen::Vector3f& b = mesh.positions[mesh.indices[t + 1]];
    const Eigen::Vector3f& c = mesh.positions[mesh.indices[t + 2]];
    const Eigen::Vector3f fn = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k) face_sum[mesh.indices[t + k]] += fn;
  }
  for (size_t v = 0; v < mesh.normals.size(); ++v) {
    Eigen::Vector3f& n = mesh.normals[v];
    if (!n.allFinite() || n.norm() < 1e-12f) n = face_sum[v];
    n = n.allFinite() && n.norm() > 1e-20f ? n.normalized() : Eigen::Vector3f::UnitZ();
  }
  return "";
}

std::string readCollisionMeshFile(const std::string& path, const Eigen::Vector3d& scale,
                                  CollisionMesh& mesh) {
  mesh = CollisionMesh{};
  Assimp::Importer importer;
  setUnitsAndAxes(importer);
  // Only positions are kept, so that joining identical vertices joins equal positions.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS |
                                  aiComponent_BONEWEIGHTS | aiComponent_MATERIALS);
  const unsigned flags = aiProcess_RemoveComponent | aiProcess_Triangulate |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType;
  std::string problem;
  const aiScene* scene = readScene(importer, path, flags, problem);
  if (scene == nullptr) return problem;
  const bool mirrored = scale.x() * scale.y() * scale.z() < 0.0;
  // One vertex per position over all meshes of the file (assimp joins within one mesh; any
  // meshes it keeps apart are joined here).
  std::map<std::array<float, 3>, int> index;
  std::size_t triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (am != nullptr && am->mVertices != nullptr) triangles += am->mNumFaces;
  }
  if (triangles > kMaxShapeTriangles) {
    return "it has " + std::to_string(triangles) + " faces, more than " +
           std::to_string(kMaxShapeTriangles) + " (kMaxShapeTriangles)";
  }
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (am == nullptr || am->mVertices == nullptr) continue;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      std::array<int, 3> tri{};
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) {
        ok = face.mIndices[k] < am->mNumVertices;
        if (!ok) break;
        const aiVector3D& p = am->mVertices[face.mIndices[k]];
        const auto [it, inserted] =
            index.emplace(std::array<float, 3>{p.x, p.y, p.z}, static_cast<int>(index.size()));
        if (inserted) {
          mesh.vertices.push_back(
              Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale));  // exact float -> double
        }
        tri[k] = it->second;
      }
      if (!ok) continue;
      // A face with two equal corners is a line: both its edges cancel, dropping it keeps the
      // rest closed.
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) continue;
      if (mirrored) std::swap(tri[1], tri[2]);
      mesh.faces.push_back(tri);
    }
  }
  if (mesh.faces.empty()) return "it has no triangles";
  // Vertices of dropped faces only: left out, renumbered (Simbody refuses unused vertices).
  std::vector<int> renumber(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> used;
  for (auto& f : mesh.faces) {
    for (int& v : f) {
      if (renumber[v] < 0) {
        renumber[v] = static_cast<int>(used.size());
        used.push_back(mesh.vertices[v]);
      }
      v = renumber[v];
    }
  }
  mesh.vertices = std::move(used);
  return "";
}

}  // namespace haptictwin::detail
