// The robot models shipped in models/ are compiled into the library, so every app runs on a
// built-in model without any file beside it.
#pragma once

#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin {

/// A built-in model's RobotModel::getSource() is this + its name.
inline constexpr const char* kBuiltinSource = "builtin:";

/// The model haptictwin-run uses when none is given.
inline constexpr const char* kDefaultBuiltinModel = "panda";

struct BuiltinModel {
  std::string name;          ///< "panda", "scara", "excavator", "ur16e"
  std::string urdf;          ///< URDF text
  ChainSpec chain;           ///< base/tip (empty: URDF defaults) and the recommended static scale
  std::vector<double> home;  ///< a comfortable start configuration (rad or m, before scaling)
  std::string description;   ///< one line for --help and logs
};

/// Names of the built-in models, sorted.
std::vector<std::string> listBuiltinModels();

/// Whether `name` is a built-in model's name (else a URDF file, for the options that take either).
bool isBuiltinModel(const std::string& name);

/// The built-in model `name`; throws ModelError listing the known names when there is none.
BuiltinModel getBuiltinModel(const std::string& name);

/// Loads built-in model `name` with its chain; `scale` > 0 overrides the recommended scale.
RobotModel loadBuiltinModel(const std::string& name, double scale = 0.0);

/// The built-in home configuration for `model` (loaded from `builtin`): prismatic entries scaled
/// by the model's scale; the model's default configuration when the builtin has no home.
Eigen::VectorXd getHomeConfiguration(const BuiltinModel& builtin, const RobotModel& model);

}  // namespace haptictwin
