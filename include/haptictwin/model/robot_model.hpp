// The immutable description of the programmed robot's serial chain: joints, limits, scaling.
// Built once (normally by loadRobotModel() from URDF); every engine and the twin share it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "haptictwin/model/joint.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

/// What to do with an initial configuration that lies outside the joint limits.
enum class OutOfLimits {
  kReject,  ///< throw ConfigurationError naming the joint and value (the default)
  kClamp,   ///< move the offending joints onto the nearest limit
};

class RobotModel {
 public:
  /// Validates and stores a chain. Throws ModelError when there are no joints, an axis is not a
  /// unit vector, a limit is NaN or lower > upper, or a transform is not finite.
  /// `source` names where the chain came from (a file path), for error messages.
  RobotModel(std::string robot_name, std::string source, std::string base_link,
             std::string tip_link, double scale, std::vector<Joint> joints,
             const Eigen::Isometry3d& X_CE);

  const std::string& getRobotName() const { return robot_name_; }
  const std::string& getSource() const { return source_; }
  /// URDF link that is the twin's base frame R.
  const std::string& getBaseLink() const { return base_link_; }
  /// URDF link that is the end-effector frame E.
  const std::string& getTipLink() const { return tip_link_; }
  /// Static scaling factor (dimensionless) already applied to translations and prismatic limits.
  double getScale() const { return scale_; }

  int getNumJoints() const { return static_cast<int>(joints_.size()); }
  const std::vector<Joint>& getJoints() const { return joints_; }
  const Joint& getJoint(int i) const { return joints_.at(static_cast<size_t>(i)); }
  std::optional<int> findJointIndex(const std::string& name) const;

  /// Pose of E in the last moving body frame C_n (translation scaled, m).
  const Eigen::Isometry3d& getX_CE() const { return X_CE_; }

  /// Lower/upper position limits (rad or m); +-infinity for continuous joints.
  const Eigen::VectorXd& getLowerLimits() const { return lower_; }
  const Eigen::VectorXd& getUpperLimits() const { return upper_; }

  /// Forward kinematics by direct composition of the joint transforms: X_RE(q). This is the
  /// independent reference the engines are tested against. q in rad or m.
  Eigen::Isometry3d calcX_RE(const Eigen::VectorXd& q) const;

  /// Pose of every moving body frame C_i in R at q (size n).
  std::vector<Eigen::Isometry3d> calcBodyPoses(const Eigen::VectorXd& q) const;

  /// A configuration inside the limits: per joint 0 when 0 is inside the range, otherwise the
  /// middle of the range.
  Eigen::VectorXd getDefaultConfiguration() const;

  /// Checks size and finiteness of q and that every joint is within its limits. Returns q, or
  /// with kClamp a copy with out-of-range joints moved onto their limits. Throws
  /// ConfigurationError naming the joint, its value and its limits.
  Eigen::VectorXd checkConfiguration(const Eigen::VectorXd& q,
                                     OutOfLimits policy = OutOfLimits::kReject) const;

  /// Checks size and finiteness of a joint velocity vector (rad/s or m/s).
  void checkVelocity(const Eigen::VectorXd& qd) const;

  /// One line per joint: "name type axis [lower, upper]"; for logs and --help output.
  std::string describe() const;

 private:
  std::string robot_name_;
  std::string source_;
  std::string base_link_;
  std::string tip_link_;
  double scale_;
  std::vector<Joint> joints_;
  Eigen::Isometry3d X_CE_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace haptictwin
