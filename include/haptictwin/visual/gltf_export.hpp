// The twin's visuals as one glTF 2.0 binary (.glb) for the three.js browser view.
//
// Scene layout (names are the viewer's contract):
//   "twin"                       root node
//     "body_base"                the fixed base R
//     "body_0" ... "body_<n-1>"  the moving bodies C_i (always all n, with or without visuals)
//       "<link>_<k>"             the k-th visual of URDF link <link> (k = 0, 1, ... per link),
//                                transform X_BV, one mesh each
//     "scene"                    only with a Scene: the work cell, fixed in R like body_base but
//                                a node of its own, so that tinting the base leaves it alone
//       "scene_<link>_<k>"       the k-th visual of the scene's link <link>, transform X_BV (its
//                                pose in R), one mesh each, in the scene's URDF colours
// Every body node has the identity transform: the viewer sets each body node's pose every frame
// to the twin's X_RC_i (and leaves body_base at the identity). Coordinates are those of R (z up,
// metres); the viewer rotates the scene into three.js's y-up convention.
//
// Each visual has its own PBR material: base colour = the URDF rgba, metallic 0, roughness 0.6;
// a colour with alpha < 1 is exported with alphaMode BLEND.
#pragma once

#include <cstdint>
#include <vector>

#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin {

struct Scene;

/// The .glb file bytes for `visuals` and, when `scene` is given, the scene's visuals
/// (Scene::visuals, all on the fixed base R) under the node "scene". Visual meshes without
/// triangles are left out. Throws std::runtime_error with assimp's message when the export fails.
std::vector<std::uint8_t> exportGlb(const VisualModel& visuals, const Scene* scene = nullptr);

}  // namespace haptictwin
