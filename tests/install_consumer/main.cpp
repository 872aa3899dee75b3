// Loads an installed model file, steps the twin once and prints the flange setpoint.
#include <haptictwin/model/urdf_loader.hpp>
#include <haptictwin/twin.hpp>
#include <iostream>

int main() {
  auto model = std::make_shared<const haptictwin::RobotModel>(
      haptictwin::loadRobotModel(std::string(MODELS_DIR) + "/scara.urdf"));
  haptictwin::Twin twin(model, haptictwin::TwinParameters{}, haptictwin::TwinPlacement{});
  haptictwin::Vector6d w = haptictwin::Vector6d::Zero();
  w[1] = 10.0;
  const Eigen::Isometry3d& X_HF = twin.step(1e-3, w);
  std::cout << "consumer ok " << model->getNumJoints() << " joints, setpoint "
            << X_HF.translation().transpose() << "\n";
  return 0;
}
