#include "simulated_robot.hpp"

namespace haptictwin {

SimulatedBridgeRobot::SimulatedBridgeRobot(const HapticRobotParameters& robot,
                                           const OperatorParameters& hand,
                                           const app::HandMotionOptions& motion, double rate_hz,
                                           const Eigen::Isometry3d& X_HF)
    : robot_(robot), hand_(hand), motion_(motion), rate_hz_(rate_hz) {
  station_.emplace(makeStation(X_HF));
}

void SimulatedBridgeRobot::restartAt(const Eigen::Isometry3d& X_HF) {
  station_.emplace(makeStation(X_HF));
}

SimulatedStation SimulatedBridgeRobot::makeStation(const Eigen::Isometry3d& X_HF) const {
  return SimulatedStation(robot_, hand_,
                          app::makeHandTarget(motion_, Eigen::Isometry3d::Identity()),
                          1.0 / rate_hz_, X_HF);
}

}  // namespace haptictwin
