// The twin's own collision geometry: the PR URDF's <collision> elements, attached to the twin's
// bodies exactly as loadVisualModel attaches visuals, scaled with the model.
#pragma once

#include <string>
#include <vector>

#include "haptictwin/contact/collision_shape.hpp"
#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin {

/// Every <collision> of the links named in `links` (empty: every link with collision geometry),
/// on its body (placeUrdfLinks: the body its visuals are on), every length times
/// model.getScale() (origins, primitive sizes, mesh vertices), each as a closed mesh refined to
/// `resolution_m` (m, after the scale: in R, as the scene's meshes, so that a robot scaled down
/// resolves contact as finely as the cell it touches). Shapes come in the
/// order of placeUrdfLinks, each link's in document order; `where` is "<source>:<line>". Throws
/// ModelError naming `source` (the URDF file) and the line when a name in `links` is not a link of
/// the URDF (with the closest names), a named link has no <collision>, a mesh is missing,
/// unreadable or open, a size is not positive, or the triangles exceed kMaxTotalTriangles.
std::vector<CollisionShape> loadTwinCollision(const RobotModel& model, const std::string& urdf_text,
                                              const std::string& source,
                                              const std::vector<std::string>& links,
                                              double resolution_m,
                                              const VisualOptions& mesh_lookup);

}  // namespace haptictwin
