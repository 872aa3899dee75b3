#include "haptictwin/node/simulated_station.hpp"

#include <utility>

namespace haptictwin {

SimulatedStation::SimulatedStation(const HapticRobotParameters& robot,
                                   const OperatorParameters& hand, OperatorTarget hand_motion,
                                   double period_s, const Eigen::Isometry3d& X_HF_start)
    : robot_(robot, period_s, X_HF_start),
      hand_(hand, std::move(hand_motion)),
      period_s_(period_s),
      setpoint_(X_HF_start) {
  measured_ = robot_.measure(Vector6d::Zero());
}

void SimulatedStation::applyCommand(const DeviceCommand& command) noexcept {
  const bool follow = command.state == NodeState::kRamping || command.state == NodeState::kTaring ||
                      command.state == NodeState::kRendering || command.state == NodeState::kFrozen;
  if (follow) {
    setpoint_ = command.X_HF_setpoint;
  } else if (following_) {
    setpoint_ = robot_.getX_HF();  // connecting, stopping or unknown: hold still where it is
  }
  following_ = follow;
  node_state_ = command.state;
}

void SimulatedStation::step() noexcept {
  // The robot moves first; the sensor then reads the hand's wrench at the new pose (the order of
  // the closed-loop apps).
  robot_.step(setpoint_);
  ++steps_;
  if (!gripped_ && node_state_ == NodeState::kRendering) {
    gripped_ = true;
    grip_step_ = steps_;
    X_H_grip_ = robot_.getX_HF();
  }
  applied_.setZero();
  if (gripped_) {
    hand_time_s_ = static_cast<double>(steps_ - grip_step_) * period_s_;
    // The hand's motion is given as offsets from the grip pose: evaluate it on the flange pose
    // relative to the grip (same H axes), which gives the same wrench without rebuilding the
    // target.
    Eigen::Isometry3d X_rel = Eigen::Isometry3d::Identity();
    X_rel.translation() = robot_.getX_HF().translation() - X_H_grip_.translation();
    X_rel.linear() = robot_.getX_HF().linear() * X_H_grip_.linear().transpose();
    applied_ = hand_.calcWrench_F_H(hand_time_s_, X_rel, robot_.getVelocity_F_H());
  }
  measured_ = robot_.measure(applied_);
}

}  // namespace haptictwin
