// The URDF visuals of the twin's chain, as triangle meshes attached to the chain's bodies, for
// rendering (see gltf_export.hpp for the browser view).
//
// Every <visual> of every link of the URDF tree is attached to one body of the twin:
//  - body -1, the fixed base R: the base link, the links rigidly attached to it (fixed joints)
//    and the links upstream of it (its URDF ancestors and their other branches);
//  - body i, the moving body C_i: joint i's child link and every link reached from it through
//    joints that are not movable joints of the chain (so not beyond joint i+1). Links past the
//    tip link belong to the last body.
// Links in side branches that hang off a body through movable joints that are not in the chain
// (gripper fingers, a second arm, mimic joints) are attached rigidly to that body at their
// joint's zero position (q = 0, even when 0 is outside the joint's limits); this is by design
// and gives no warning.
//
// Lengths: the model's static scale (RobotModel::getScale()) multiplies every length: joint and
// visual origins, primitive sizes and mesh vertices, so the visuals match the scaled chain.
//
// Meshes are read with assimp (STL, COLLADA/DAE, OBJ and every other format assimp knows):
// triangulated, identical vertices joined, normals generated where the file has none (smoothing
// up to 60 degrees, so hard edges stay hard), node transforms inside the file baked into the
// vertices. COLLADA <unit meter="..."> is applied (assimp's default); the COLLADA <up_axis> is
// ignored (AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION), as RViz and Gazebo do for URDF
// meshes: assimp would otherwise rotate Z_UP files into its Y-up convention, which is wrong
// for a z-up robot description. Colours and textures inside mesh files are not used: the URDF
// material colour (or the 0.7 grey default) colours the whole visual.
//
// Problems with one visual never fail the load: a mesh that cannot be found, cannot be read,
// has no triangles, or an unsupported geometry adds ONE warning (naming the link, the URI and
// where it looked or why it failed) and a stand-in sphere of radius 0.03 m * scale at the
// visual's origin.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

/// One URDF <visual> as a triangle mesh in its visual frame V.
struct VisualMesh {
  /// URDF link the visual belongs to.
  std::string link;
  /// -1: the fixed base R; i in [0, n): moving body C_i (see the file comment for which links).
  int body = -1;
  /// Pose of the visual frame V in the body frame (C_i, or R for body -1); translation scaled, m.
  Eigen::Isometry3d X_BV = Eigen::Isometry3d::Identity();
  /// Vertices in V, URDF mesh scale (per axis) and model scale applied, m.
  std::vector<Eigen::Vector3f> positions;
  /// Unit normals, one per vertex, in V.
  std::vector<Eigen::Vector3f> normals;
  /// Triangle list: 3 indices into `positions` per triangle, counter-clockwise seen from outside.
  std::vector<std::uint32_t> indices;
  /// URDF material colour (inline, or by name from the robot's top-level <material>s); 0.7 grey
  /// opaque when the visual has none.
  Eigen::Vector4f rgba = Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f);
  /// "mesh <resolved path>", "box", "cylinder", "sphere", or "stand-in for <uri>".
  std::string source;
};

/// The visuals of a whole twin.
struct VisualModel {
  /// Number of moving bodies (== RobotModel::getNumJoints()); bodies are -1 .. num_bodies - 1.
  int num_bodies = 0;
  std::vector<VisualMesh> meshes;
  /// One line per visual that was replaced by a stand-in (or had an undefined material).
  std::vector<std::string> warnings;
};

struct VisualOptions {
  /// Directory of the URDF file: relative mesh URIs and file:// URIs resolve against it. Empty
  /// for URDF text without a file (relative URIs are then looked up in search_path only).
  std::string urdf_dir;
  /// Directories tried, in order, for package://pkg/rest (and model://pkg/rest) as
  /// <dir>/pkg/rest, then <dir>/rest, and for relative URIs not found next to the URDF, as
  /// <dir>/<relative uri>.
  std::vector<std::string> search_path;
};

/// VisualOptions::urdf_dir for the URDF file `urdf_file`: its directory, "." for a bare file
/// name (whose meshes sit in the working directory beside it).
std::string urdfDirOf(const std::string& urdf_file);

/// The file that a URDF mesh filename `uri` names, resolved exactly as loadVisualModel resolves
/// it (package://, model://, file://, absolute or relative paths against `options`): an existing
/// file's path (absolute when the URDF directory or search path is), or "" when no candidate
/// exists or the URI cannot be resolved (malformed, unsupported scheme).
std::string resolveMeshFile(const std::string& uri, const VisualOptions& options);

/// Loads every visual of `urdf_text` (the URDF `model` was loaded from, with the same chain) and
/// attaches it to the model's bodies. Throws ModelError only when the URDF does not parse or a
/// link or joint of the model's chain is not in it (a programming error: the text is not the
/// one the model came from). Every per-visual problem is a warning (see the file comment).
/// Thread-safe (no shared state); urdfdom's console messages are not captured.
VisualModel loadVisualModel(const RobotModel& model, const std::string& urdf_text,
                            const VisualOptions& options);

/// Where one URDF link sits on the twin's bodies (the assignment of the file comment).
struct LinkPlacement {
  std::string link;
  int body = -1;  ///< -1: the fixed base R; i: the moving body C_i
  /// Pose of the link frame L in the body frame (C_i, or R for body -1); translation scaled, m.
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
};

/// Every link of `urdf_text`'s tree with its body, breadth-first from the bodies' first links,
/// as loadVisualModel attaches the visuals (it passes model.getScale() as `length_scale`; pass 1
/// for a URDF whose lengths are already scaled: makeRobotDescription). Throws as loadVisualModel.
std::vector<LinkPlacement> placeUrdfLinks(const RobotModel& model, const std::string& urdf_text,
                                          double length_scale);

/// The default mesh search path: the directories listed in the environment variable
/// HAPTICTWIN_MESH_PATH (colon separated), then those of the compile-time list
/// HAPTICTWIN_DEFAULT_MESH_PATH (colon separated; empty when the macro is not defined). Empty
/// entries are skipped.
std::vector<std::string> defaultMeshSearchPath();

}  // namespace haptictwin
