#include "haptictwin/ros2/haptic_robot_kinematics.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"

namespace haptictwin {

std::string rosBaseFrameName(const RobotModel& model) {
  // The built-in ur16e is UR's DH model: its base_link is ur_description's `base`.
  const bool ur16e_dh_base = model.getSource() == kBuiltinSource + std::string("ur16e") &&
                             model.getBaseLink() == "base_link";
  return ur16e_dh_base ? std::string("base") : model.getBaseLink();
}

void checkBaseFrame(const Ros2DeviceConfig& config, const RobotModel& model) {
  const std::string model_base = rosBaseFrameName(model);
  if (config.base_frame == model_base) return;
  throw std::invalid_argument("base_frame " + quoteInput(config.base_frame) +
                              " is not the base of the haptic robot's model " +
                              quoteInput(config.robot.model) + " (base link '" +
                              model.getBaseLink() + "', ROS frame '" + model_base +
                              "'): the joint-states pose source gives the flange pose in '" +
                              model_base + "'; set base_frame to '" + model_base +
                              "' (or robot.base_link to the link base_frame names)");
}

HapticRobotKinematics::HapticRobotKinematics(std::shared_ptr<const RobotModel> model)
    : model_(std::move(model)), q_(Eigen::VectorXd::Zero(model_->getNumJoints())) {}

HapticRobotKinematics::Result HapticRobotKinematics::calcX_HF(
    const char* const* names, std::size_t name_count, const double* positions,
    std::size_t position_count, Eigen::Isometry3d& X_HF, std::string* missing) {
  const std::size_t known = std::min(name_count, position_count);
  bool finite = true;
  for (int j = 0; j < model_->getNumJoints(); ++j) {
    const std::string& joint = model_->getJoint(j).name;
    std::size_t i = 0;
    while (i < known && (names[i] == nullptr || joint != names[i])) ++i;
    if (i == known) {
      if (missing != nullptr) *missing = joint;
      return Result::kMissingJoint;
    }
    q_[j] = positions[i];
    finite = finite && std::isfinite(positions[i]);
  }
  if (!finite) return Result::kNonFinite;
  X_HF = model_->calcX_RE(q_);
  return Result::kOk;
}

}  // namespace haptictwin
