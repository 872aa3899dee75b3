// The haptic robot's joint angles for a flange pose: damped least squares on RobotModel's own
// forward kinematics (calcX_RE), warm-started from the last solution. The node turns the
// JointState back into X_HF with the same FK, so the only difference between the pose the peer
// simulates and the pose the node takes is the residual, which is reported.
#pragma once

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin::peer {

struct IkResult {
  double residual_m = 0.0, residual_rad = 0.0;  ///< |p - p*| (m), rotation angle left (rad)
  int iterations = 0;
};

class DampedIk {
 public:
  /// Starts from q_start (rad).
  DampedIk(const RobotModel& model, Eigen::VectorXd q_start);
  /// Solves X_RE(q) = X_RE_goal from the previous solution (at most max_iterations steps).
  IkResult solve(const Eigen::Isometry3d& X_RE_goal, int max_iterations = 20);
  const Eigen::VectorXd& getQ() const { return q_; }

 private:
  const RobotModel& model_;
  Eigen::VectorXd q_;
  Eigen::MatrixXd J_;
};

}  // namespace haptictwin::peer
