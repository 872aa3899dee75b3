// Loads an installed model file, steps the twin once and prints the flange setpoint and the
// session summary's step count from its JSON (the installed config finds nlohmann-json).
#include <haptictwin/io/session_summary.hpp>
#include <haptictwin/model/urdf_loader.hpp>
#include <haptictwin/twin.hpp>
#include <iostream>

int main() {
  auto model = std::make_shared<const haptictwin::RobotModel>(
      haptictwin::loadRobotModel(std::string(MODELS_DIR) + "/scara.urdf"));
  haptictwin::Twin twin(model, haptictwin::TwinParameters{}, haptictwin::TwinPlacement{});
  haptictwin::Vector6d w = haptictwin::Vector6d::Zero();
  w[1] = 10.0;
  haptictwin::SessionSummary summary(twin);
  const Eigen::Isometry3d& X_HF = twin.step(1e-3, w);
  summary.add(twin);
  const haptictwin::Json json = summary.toJson();
  std::cout << "consumer ok " << model->getNumJoints() << " joints, setpoint "
            << X_HF.translation().transpose() << ", " << json.at("steps")
            << " step in the summary\n";
  return 0;
}
