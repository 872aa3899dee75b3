// URDF (urdfdom) -> RobotModel: picks the serial chain between two links, merges fixed joints,
// validates joints and limits, and applies the static scale (paper III-B).
#pragma once

#include <string>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

struct ChainSpec {
  /// Link that becomes the twin base R. Empty: the URDF root link.
  std::string base_link;
  /// Link that becomes the end effector E. Empty: the single leaf of the tree below base_link
  /// (an error listing the candidates when there are several).
  std::string tip_link;
  /// Static scale factor (dimensionless, > 0): multiplies every translation of the chain and
  /// the prismatic limits and velocity limits.
  double scale = 1.0;
};

/// Loads the chain from a URDF file. Throws ModelError naming the file (and line, joint or link
/// where known) when the file cannot be read, is not valid URDF, or the chain is unusable.
RobotModel loadRobotModel(const std::string& urdf_path, const ChainSpec& spec = {});

/// Same, from URDF text; `source_name` stands for the file in error messages. Relative mesh
/// paths are not resolved here (the model keeps kinematics only).
RobotModel loadRobotModelFromString(const std::string& urdf_xml, const std::string& source_name,
                                    const ChainSpec& spec = {});

}  // namespace haptictwin
