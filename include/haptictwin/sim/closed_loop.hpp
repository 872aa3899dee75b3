// The paper's Fig. 3 loop without hardware: operator's hand -> force/torque sensor at the haptic
// robot's flange -> twin (adapter + engine) -> flange setpoint -> the haptic robot's tracking
// dynamics -> the handle moves -> the hand feels it.
#pragma once

#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/twin.hpp"

namespace haptictwin {

class ClosedLoop {
 public:
  /// The loop does not own its parts. The haptic robot should start at the twin's setpoint.
  ClosedLoop(Twin& twin, SimulatedHapticRobot& robot, const SimulatedOperator& hand,
             double control_period_s);

  /// One control cycle. Never allocates (in our code) or throws.
  void step() noexcept;

  double getTime() const { return time_; }
  /// The wrench the hand applied at F in H in the last cycle, and what the sensor read.
  const Vector6d& getAppliedWrench() const { return applied_; }
  const Vector6d& getMeasuredWrench() const { return measured_; }
  /// Tracking error of the haptic robot after the last cycle: |p_setpoint - p_actual| (m) and
  /// the angle between setpoint and actual orientation (rad).
  double getTranslationError() const { return error_p_; }
  double getRotationError() const { return error_r_; }

  const Twin& getTwin() const { return twin_; }
  const SimulatedHapticRobot& getRobot() const { return robot_; }

 private:
  Twin& twin_;
  SimulatedHapticRobot& robot_;
  const SimulatedOperator& hand_;
  double dt_;
  double time_ = 0.0;
  long steps_ = 0;
  Vector6d applied_ = Vector6d::Zero(), measured_ = Vector6d::Zero();
  double error_p_ = 0.0, error_r_ = 0.0;
};

}  // namespace haptictwin
