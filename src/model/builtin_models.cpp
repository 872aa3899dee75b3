#include "haptictwin/model/builtin_models.hpp"

#include <algorithm>
#include <map>

#include "builtin_model_data.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

struct Extras {
  double scale;
  std::vector<double> home;
  const char* description;
};

// Chains use the URDF defaults (root -> single leaf); these add what URDF cannot say.
const std::map<std::string, Extras>& extras() {
  static const std::map<std::string, Extras> table = {
      {"panda",
       {1.0,
        {0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398},
        "Franka Emika Panda, 7 revolute joints (redundant), Franka's published kinematics"}},
      {"scara",
       {1.0, {0.3, 0.8, 0.05, 0.0}, "SCARA RRPR, 4 joints, singular when stretched (q2 = 0)"}},
      {"excavator",
       {0.1,
        {0.0, 0.4, 1.6, 1.2},
        "~20 t crawler excavator arm: swing, boom, stick, bucket (scaled 1:10)"}},
      {"ur16e",
       {1.0,
        {0.0, -1.570796, 1.570796, -1.570796, -1.570796, 0.0},
        "Universal Robots UR16e, 6 revolute joints (the paper's haptic robot)"}},
  };
  return table;
}

}  // namespace

std::vector<std::string> listBuiltinModels() {
  std::vector<std::string> names;
  for (const detail::EmbeddedModel* m = detail::kEmbeddedModels; m->name; ++m) {
    names.emplace_back(m->name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool isBuiltinModel(const std::string& name) {
  const std::vector<std::string> names = listBuiltinModels();
  return std::find(names.begin(), names.end(), name) != names.end();
}

BuiltinModel getBuiltinModel(const std::string& name) {
  for (const detail::EmbeddedModel* m = detail::kEmbeddedModels; m->name; ++m) {
    if (name != m->name) continue;
    BuiltinModel out;
    out.name = m->name;
    out.urdf = m->urdf;
    auto it = extras().find(name);
    if (it != extras().end()) {
      out.chain.scale = it->second.scale;
      out.home = it->second.home;
      out.description = it->second.description;
    }
    return out;
  }
  throw ModelError("no built-in model " + quoteInput(name) +
                   knownAndClosest(name, listBuiltinModels(), "built-in"));
}

RobotModel loadBuiltinModel(const std::string& name, double scale) {
  BuiltinModel builtin = getBuiltinModel(name);
  if (scale > 0.0) builtin.chain.scale = scale;
  return loadRobotModelFromString(builtin.urdf, kBuiltinSource + name, builtin.chain);
}

Eigen::VectorXd getHomeConfiguration(const BuiltinModel& builtin, const RobotModel& model) {
  if (builtin.home.empty()) return model.getDefaultConfiguration();
  if (static_cast<int>(builtin.home.size()) != model.getNumJoints()) {
    throw ModelError("built-in model '" + builtin.name + "': home has " +
                     std::to_string(builtin.home.size()) + " values for " +
                     std::to_string(model.getNumJoints()) + " joints");
  }
  Eigen::VectorXd q(model.getNumJoints());
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const bool prismatic = model.getJoint(i).type == JointType::kPrismatic;
    q[i] = builtin.home[static_cast<size_t>(i)] * (prismatic ? model.getScale() : 1.0);
  }
  return q;
}

}  // namespace haptictwin
