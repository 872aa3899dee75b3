#include "haptictwin/sim/closed_loop.hpp"

#include "haptictwin/sim/rotation_math.hpp"

namespace haptictwin {

ClosedLoop::ClosedLoop(Twin& twin, SimulatedHapticRobot& robot, const SimulatedOperator& hand,
                       double control_period_s)
    : twin_(twin), robot_(robot), hand_(hand), dt_(control_period_s) {}

void ClosedLoop::step() noexcept {
  applied_ = hand_.calcWrench_F_H(time_, robot_.getX_HF(), robot_.getVelocity_F_H());
  measured_ = robot_.measure(applied_);
  const Eigen::Isometry3d& X_HF_setpoint = twin_.step(dt_, measured_);
  robot_.step(X_HF_setpoint);
  ++steps_;
  time_ = static_cast<double>(steps_) * dt_;
  error_p_ = (X_HF_setpoint.translation() - robot_.getX_HF().translation()).norm();
  error_r_ = calcRotationAngle(X_HF_setpoint.linear(), robot_.getX_HF().linear());
}

}  // namespace haptictwin
