#include "haptictwin/model/haptic_robot_model.hpp"

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin {

RobotModel loadHapticRobotModel(const HapticRobotSpec& spec) {
  ChainSpec chain;
  std::string urdf, source;
  for (const std::string& name : listBuiltinModels()) {
    if (name != spec.model) continue;
    const BuiltinModel builtin = getBuiltinModel(name);
    chain = builtin.chain;
    urdf = builtin.urdf;
    source = kBuiltinSource + name;
  }
  if (!spec.base_link.empty()) chain.base_link = spec.base_link;
  if (!spec.flange_link.empty()) chain.tip_link = spec.flange_link;
  chain.scale = 1.0;  // the haptic robot itself, never scaled
  if (source.empty()) return loadRobotModel(spec.model, chain);
  return loadRobotModelFromString(urdf, source, chain);
}

Eigen::VectorXd hapticRobotHome(const HapticRobotSpec& spec, const RobotModel& model) {
  for (const std::string& name : listBuiltinModels()) {
    if (name == spec.model && spec.base_link.empty() && spec.flange_link.empty()) {
      return getHomeConfiguration(getBuiltinModel(name), model);
    }
  }
  return model.getDefaultConfiguration();
}

}  // namespace haptictwin
