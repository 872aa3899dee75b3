// The robot that haptictwin-device-sim serves: the simulated station (a simulated haptic robot
// and a simulated operator who grips the handle once the node renders) behind BridgeRobot.
#pragma once

#include <optional>

#include "bridge_loop.hpp"
#include "haptictwin/node/simulated_station.hpp"
#include "simulation_options.hpp"

namespace haptictwin {

class SimulatedBridgeRobot : public BridgeRobot {
 public:
  /// The station stepped at rate_hz (Hz), its flange at X_HF in H (m) at start.
  SimulatedBridgeRobot(const HapticRobotParameters& robot, const OperatorParameters& hand,
                       const app::HandMotionOptions& motion, double rate_hz,
                       const Eigen::Isometry3d& X_HF);

  void applyCommand(const DeviceCommand& command) override { station_->applyCommand(command); }
  void step() override { station_->step(); }
  Vector6d getMeasuredWrench_F_H() const override { return station_->getMeasuredWrench_F_H(); }
  Eigen::Isometry3d getX_HF() const override { return station_->getX_HF(); }

  const SimulatedStation& getStation() const { return *station_; }
  /// A new station with its flange at X_HF in H (m), the grip forgotten (a process restart).
  void restartAt(const Eigen::Isometry3d& X_HF);

 private:
  SimulatedStation makeStation(const Eigen::Isometry3d& X_HF) const;

  HapticRobotParameters robot_;
  OperatorParameters hand_;
  app::HandMotionOptions motion_;
  double rate_hz_;
  std::optional<SimulatedStation> station_;
};

}  // namespace haptictwin
