// Can the haptic robot put its flange F at a pose X_HF? Inverse kinematics on the haptic robot's
// model (KDL's Levenberg-Marquardt solver from several starts), every answer verified by our own
// forward kinematics (RobotModel::calcX_RE), then judged against the robot's joint limits (with a
// margin) and its distance to a singularity. A pose is called reachable only with a solution that
// reproduces it to the tolerance; "out of reach" means that no start converged, never that a
// solution was found but not reported (docs/fit.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

struct IkSettings {
  double tolerance_m = 1e-9;            ///< m: largest position residual of a solution
  double tolerance_rad = 1e-9;          ///< rad: largest rotation residual of a solution
  double joint_margin = 0.0;            ///< rad or m kept from every position limit
  double max_condition_number = 100.0;  ///< largest accepted conditionNumber() (dimensionless)
  int starts = 32;                      ///< starts tried per pose: the seed, then fixed spread ones
  int max_iterations = 30;              ///< of the LM solver per start
  std::uint64_t seed = 1;               ///< of the fixed starts (the same for every pose)
};

/// What a pose is, for the haptic robot.
enum class Reach {
  kReachable,     ///< a solution within the limits (less the margin), not near a singularity
  kNearSingular,  ///< solutions within the limits, all closer to a singularity than allowed
  kJointLimits,   ///< solutions, all beyond a limit (or its margin)
  kOutOfReach,    ///< no solution found: beyond the arm's reach or orientation range
};

/// "reachable", "near_singular", "joint_limits", "out_of_reach".
const char* toString(Reach r);

struct IkSolution {
  Reach reach = Reach::kOutOfReach;
  /// rad or m: the best solution found (kReachable, or the least bad of the others); empty for
  /// kOutOfReach.
  Eigen::VectorXd q;
  double residual_m = 0.0, residual_rad = 0.0;  ///< of q (m, rad)
  /// rad or m: the smallest distance of q to a position limit (negative: beyond it; +inf for a
  /// robot of continuous joints only), and which joint it is (-1: none).
  double joint_margin = 0.0;
  int limiting_joint = -1;
  double condition_number = 0.0;  ///< of q (conditionNumber())
  int starts_tried = 0;
};

/// The haptic robot's IK. Not real-time: it allocates (construction and every solve). Not
/// thread-safe: its const methods use KDL solvers that keep state (one object per thread:
/// IkWorkers).
class HapticRobotIk {
 public:
  /// `model`: the haptic robot from H to F (loadHapticRobotModel). Throws ParameterError for a
  /// setting out of range (naming the field), and for a chain of no length.
  HapticRobotIk(std::shared_ptr<const RobotModel> model, const IkSettings& settings);
  ~HapticRobotIk();
  HapticRobotIk(const HapticRobotIk&) = delete;
  HapticRobotIk& operator=(const HapticRobotIk&) = delete;

  /// The best joint solution for X_HF (m). Starts from q_seed (rad or m), then from the fixed
  /// starts, until one gives a reachable solution; among lesser ones the least bad, nearest to
  /// q_seed, is kept. Deterministic. Throws ParameterError for a seed of the wrong size.
  IkSolution solve(const Eigen::Isometry3d& X_HF, const Eigen::VectorXd& q_seed) const;

  /// sigma_max / sigma_min of the flange's 6 x n Jacobian in H at q, with its translational rows
  /// divided by getReach_m() (so both halves are per radian of joint motion), over its min(6, n)
  /// singular values: +inf at a singularity. The joint speeds a flange motion needs are at most
  /// this many times those of the best direction's: 100 (the default limit) lets the haptic robot
  /// move its weakest direction a hundredth as fast as its best at the same joint speeds. A robot
  /// of fewer than six joints is judged within the motions it has.
  double conditionNumber(const Eigen::VectorXd& q) const;
  /// The singular values of that scaled Jacobian, largest first (min(6, n) of them; per rad).
  Eigen::VectorXd scaledSingularValues(const Eigen::VectorXd& q) const;

  /// m: an upper bound of |p_HF - p_HJ1| (joint 1's origin to the flange) over all q: the sum of
  /// the chain's offsets and prismatic travel. A pose farther away is out of reach without IK.
  double getReach_m() const { return reach_m_; }
  const RobotModel& getModel() const { return *model_; }
  const std::shared_ptr<const RobotModel>& getModelPtr() const { return model_; }
  const IkSettings& getSettings() const { return settings_; }

 private:
  struct Kdl;
  void polish(const Eigen::Isometry3d& X_HF, Eigen::VectorXd& q) const;
  std::shared_ptr<const RobotModel> model_;
  IkSettings settings_;
  double reach_m_ = 0.0;
  std::vector<Eigen::VectorXd> starts_;
  std::unique_ptr<Kdl> kdl_;
};

}  // namespace haptictwin
