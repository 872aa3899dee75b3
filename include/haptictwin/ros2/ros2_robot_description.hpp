// The twin's robot description for ROS 2 viewers (RViz2's RobotModel display, iviz): its URDF
// with every length scaled as the twin's model scales it (RobotModel::getScale()), so the
// drawn twin matches the chain the operator feels and the frames on /tf.
#pragma once

#include <string>
#include <vector>

#include "haptictwin/visual/visual_model.hpp"

namespace haptictwin {

/// `urdf_text` with every length multiplied by `scale` (> 0): joint origins' xyz, visual and
/// collision origins' xyz, box sizes, cylinder radius and length, sphere radius, mesh scale
/// (inertials too). Angles and everything else are kept. Scale 1 returns the text unchanged.
/// Throws ModelError when the text is not URDF, std::invalid_argument for a scale that is not
/// finite and > 0.
std::string makeRobotDescription(const std::string& urdf_text, double scale);

/// The twin's robot description and what could not be made portable in it.
struct RobotDescription {
  std::string urdf;
  /// One line per mesh filename left as it was because it resolves to no file.
  std::vector<std::string> warnings;
};

/// makeRobotDescription(urdf_text, scale) with every mesh filename that is not a package://,
/// file:// or http(s):// URI (a relative or absolute path) rewritten to the absolute file:// URI
/// of the file it names, resolved as the visual model resolves meshes (resolveMeshFile with
/// `meshes`: the URDF file's directory, the mesh search path): RViz2's resource retriever cannot
/// resolve a path relative to a URDF it never read. Text unchanged when nothing is scaled or
/// rewritten. Throws as makeRobotDescription.
RobotDescription makeRobotDescription(const std::string& urdf_text, double scale,
                                      const VisualOptions& meshes);

}  // namespace haptictwin
