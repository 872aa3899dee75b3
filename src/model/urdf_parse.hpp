// Internal: the urdfdom parse and pose conversion that the URDF loader and the visual model
// share.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <string>

#include "urdf_xml.hpp"

namespace haptictwin::detail {

struct ParsedUrdf {
  urdf::ModelInterfaceSharedPtr model;  ///< never null
  UrdfXmlIndex index;
};

/// Checks URDF text (checkUrdfText: size, depth, attributes; checkUrdfXml: XML, limits, tree)
/// and then parses it with urdfdom, one parse at a time (urdfdom reports through
/// console_bridge, which is process-global), collecting urdfdom's error messages. Throws
/// ModelError naming the problem, or "<source>: invalid URDF: <messages>".
ParsedUrdf parseUrdf(const std::string& xml, const std::string& source);

/// parseUrdf's model only.
urdf::ModelInterfaceSharedPtr parseUrdfText(const std::string& xml, const std::string& source);

/// A URDF pose as an isometry, with its translation multiplied by `scale` (dimensionless).
Eigen::Isometry3d toIsometry(const urdf::Pose& pose, double scale);

}  // namespace haptictwin::detail
