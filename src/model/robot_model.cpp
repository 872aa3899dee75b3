#include "haptictwin/model/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/model_limits.hpp"
#include "urdf_text.hpp"

namespace haptictwin {
namespace {

bool isFinite(const Eigen::Isometry3d& X) {
  return X.matrix().allFinite();
}

}  // namespace

RobotModel::RobotModel(std::string robot_name, std::string source, std::string base_link,
                       std::string tip_link, double scale, std::vector<Joint> joints,
                       const Eigen::Isometry3d& X_CE)
    : robot_name_(std::move(robot_name)),
      source_(std::move(source)),
      base_link_(std::move(base_link)),
      tip_link_(std::move(tip_link)),
      scale_(scale),
      joints_(std::move(joints)),
      X_CE_(X_CE) {
  const std::string where =
      source_ + ": chain " + shownInput(base_link_) + " -> " + shownInput(tip_link_);
  checkModelScale(scale_, where);
  if (joints_.empty()) {
    throw ModelError(where + ": the chain has no movable joint");
  }
  if (!isFinite(X_CE_)) throw ModelError(where + ": tip transform is not finite");
  checkModelLength(X_CE_.translation().stableNorm(), "tip offset", where);
  const int n = getNumJoints();
  lower_.resize(n);
  upper_.resize(n);
  double reach_m = X_CE_.translation().stableNorm();
  for (int i = 0; i < n; ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    checkJointValues(j, source_ + ": joint " + quoteInput(j.name));
    reach_m += j.X_PJ.translation().stableNorm();
    lower_[i] = j.hasPositionLimits() ? j.lower : -std::numeric_limits<double>::infinity();
    upper_[i] = j.hasPositionLimits() ? j.upper : std::numeric_limits<double>::infinity();
  }
  checkModelLength(reach_m, "reach (the sum of the origin distances)", where);
}

std::optional<int> RobotModel::findJointIndex(const std::string& name) const {
  for (int i = 0; i < getNumJoints(); ++i) {
    if (joints_[static_cast<size_t>(i)].name == name) return i;
  }
  return std::nullopt;
}

std::vector<Eigen::Isometry3d> RobotModel::calcBodyPoses(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> X_RC(joints_.size());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (size_t i = 0; i < joints_.size(); ++i) {
    X = X * joints_[i].X_PJ * joints_[i].calcMotion(q[static_cast<Eigen::Index>(i)]);
    X_RC[i] = X;
  }
  return X_RC;
}

Eigen::Isometry3d RobotModel::calcX_RE(const Eigen::VectorXd& q) const {
  return calcBodyPoses(q).back() * X_CE_;
}

Eigen::VectorXd RobotModel::getDefaultConfiguration() const {
  Eigen::VectorXd q(getNumJoints());
  for (int i = 0; i < getNumJoints(); ++i) {
    q[i] = (lower_[i] <= 0.0 && 0.0 <= upper_[i]) ? 0.0 : 0.5 * (lower_[i] + upper_[i]);
  }
  return q;
}

Eigen::VectorXd RobotModel::checkConfiguration(const Eigen::VectorXd& q, OutOfLimits policy) const {
  if (q.size() != getNumJoints()) {
    throw ConfigurationError(source_ + ": configuration has " + std::to_string(q.size()) +
                             " values but the chain " + base_link_ + " -> " + tip_link_ + " has " +
                             std::to_string(getNumJoints()) + " movable joints");
  }
  Eigen::VectorXd out = q;
  for (int i = 0; i < getNumJoints(); ++i) {
    const Joint& j = joints_[static_cast<size_t>(i)];
    if (!std::isfinite(q[i])) {
      throw ConfigurationError(source_ + ": joint " + quoteInput(j.name) + ": initial position " +
                               detail::formatValue(q[i]) + " is not finite");
    }
    if (q[i] < lower_[i] || q[i] > upper_[i]) {
      if (policy == OutOfLimits::kClamp) {
        out[i] = std::min(std::max(q[i], lower_[i]), upper_[i]);
      } else {
        throw OutOfLimitsError(source_ + ": joint " + quoteInput(j.name) + ": initial position " +
                               detail::formatValue(q[i]) + " is outside its limits [" +
                               detail::formatValue(lower_[i]) + ", " +
                               detail::formatValue(upper_[i]) + "]");
      }
    }
  }
  return out;
}

void RobotModel::checkVelocity(const Eigen::VectorXd& qd) const {
  if (qd.size() != getNumJoints()) {
    throw ConfigurationError(source_ + ": velocity has " + std::to_string(qd.size()) +
                             " values, expected " + std::to_string(getNumJoints()));
  }
  for (int i = 0; i < getNumJoints(); ++i) {
    if (!std::isfinite(qd[i])) {
      throw ConfigurationError(source_ + ": joint " + quoteInput(getJoint(i).name) + ": velocity " +
                               detail::formatValue(qd[i]) + " is not finite");
    }
  }
}

std::string RobotModel::describe() const {
  std::ostringstream out;
  out << robot_name_ << " (" << source_ << "), chain " << base_link_ << " -> " << tip_link_
      << ", scale " << scale_ << ", " << getNumJoints() << " joints\n";
  for (const Joint& j : joints_) {
    out << "  " << j.name << "  " << toString(j.type) << "  axis [" << j.axis.transpose() << "]";
    if (j.hasPositionLimits()) out << "  [" << j.lower << ", " << j.upper << "]";
    out << "\n";
  }
  return out.str();
}

}  // namespace haptictwin
