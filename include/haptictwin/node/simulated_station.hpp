// The device side of a simulated haptic robot: the simulated haptic robot of the closed-loop
// apps plus a simulated operator who grips the handle once the node starts rendering. Both the
// in-process SimulatedHapticDevice and the reference device process (haptictwin-device-sim)
// run one of these, so the two paths see the same physics.
#pragma once

#include <cstdint>

#include "haptictwin/node/haptic_device.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"

namespace haptictwin {

class SimulatedStation {
 public:
  /// `hand_motion` is relative to the grip: its poses are offsets (translation in H, rotation
  /// about H's axes) from the flange pose at the moment the node starts rendering, and its time
  /// starts there. The robot starts at rest at X_HF_start and steps every period_s seconds.
  SimulatedStation(const HapticRobotParameters& robot, const OperatorParameters& hand,
                   OperatorTarget hand_motion, double period_s,
                   const Eigen::Isometry3d& X_HF_start);

  /// Takes the node's latest command. The robot follows the setpoint while the node is ramping,
  /// taring, rendering or frozen; in any other state (connecting, stopping, unknown) it holds
  /// still where it is, as docs/protocol.md asks of a bridge. Never allocates or throws.
  void applyCommand(const DeviceCommand& command) noexcept;
  /// One device period: the robot tracks the setpoint, then the sensor reads the hand.
  void step() noexcept;

  /// The sensor's reading after the last step: raw, with the robot's bias and noise [N; N m].
  const Vector6d& getMeasuredWrench_F_H() const { return measured_; }
  /// What the hand applied in the last step (zero before the grip and after the release).
  const Vector6d& getAppliedWrench_F_H() const { return applied_; }
  const Eigen::Isometry3d& getX_HF() const { return robot_.getX_HF(); }
  const Eigen::Isometry3d& getX_HF_setpoint() const { return setpoint_; }
  bool isGripped() const { return gripped_; }
  /// Time since the grip (s), 0 before.
  double getHandTime_s() const { return hand_time_s_; }
  NodeState getNodeState() const { return node_state_; }
  std::uint64_t getNumSteps() const { return steps_; }

 private:
  SimulatedHapticRobot robot_;
  SimulatedOperator hand_;
  double period_s_;
  Eigen::Isometry3d setpoint_;
  Eigen::Isometry3d X_H_grip_ = Eigen::Isometry3d::Identity();
  NodeState node_state_ = NodeState::kConnecting;
  bool gripped_ = false, following_ = false;
  double hand_time_s_ = 0.0;
  std::uint64_t steps_ = 0, grip_step_ = 0;
  Vector6d applied_ = Vector6d::Zero(), measured_ = Vector6d::Zero();
};

}  // namespace haptictwin
