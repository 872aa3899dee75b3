// Internal: the urdfdom parse and pose conversion that the URDF loader and the visual model
// share.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <string>

namespace haptictwin::detail {

/// Parses URDF text with urdfdom, one parse at a time (urdfdom reports through console_bridge,
/// which is process-global), and collects urdfdom's error messages. Throws ModelError
/// "<source>: invalid URDF: <messages>".
urdf::ModelInterfaceSharedPtr parseUrdfText(const std::string& xml, const std::string& source);

/// A URDF pose as an isometry, with its translation multiplied by `scale` (dimensionless).
Eigen::Isometry3d toIsometry(const urdf::Pose& pose, double scale);

}  // namespace haptictwin::detail
