#include "haptictwin/model/haptic_robot_model.hpp"

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin {

RobotModel loadHapticRobotModel(const HapticRobotSpec& spec) {
  const bool builtin = isBuiltinModel(spec.model);
  ChainSpec chain = builtin ? getBuiltinModel(spec.model).chain : ChainSpec{};
  if (!spec.base_link.empty()) chain.base_link = spec.base_link;
  if (!spec.flange_link.empty()) chain.tip_link = spec.flange_link;
  chain.scale = 1.0;  // the haptic robot itself, never scaled
  if (!builtin) return loadRobotModel(spec.model, chain);
  return loadRobotModelFromString(getBuiltinModel(spec.model).urdf, kBuiltinSource + spec.model,
                                  chain);
}

Eigen::VectorXd hapticRobotHome(const HapticRobotSpec& spec, const RobotModel& model) {
  if (isBuiltinModel(spec.model) && spec.base_link.empty() && spec.flange_link.empty()) {
    return getHomeConfiguration(getBuiltinModel(spec.model), model);
  }
  return model.getDefaultConfiguration();
}

}  // namespace haptictwin
