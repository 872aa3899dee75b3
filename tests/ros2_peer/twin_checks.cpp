#include "twin_checks.hpp"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin::peer {

void CheckCount::fail(const std::string& why) {
  if (failed++ == 0) first_failure = why;
}

nlohmann::json CheckCount::toJson() const {
  return {{"passed", passed}, {"failed", failed}, {"first_failure", first_failure}};
}

namespace {

constexpr std::size_t kRecentJointStates = 64;  // a /tf message is matched against these
constexpr int kMaxTfWait = 16;                  // JointStates a /tf message may wait for

Eigen::Isometry3d toIsometry(const geometry_msgs_msg_dds__Transform_& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t.translation_.x_, t.translation_.y_, t.translation_.z_);
  X.linear() = Eigen::Quaterniond(t.rotation_.w_, t.rotation_.x_, t.rotation_.y_, t.rotation_.z_)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

}  // namespace

TwinChecks::TwinChecks(std::shared_ptr<const RobotModel> twin, const Eigen::Isometry3d& X_HR,
                       std::string base_frame, const std::string& tf_prefix, double tolerance_m,
                       double tolerance_rad)
    : twin_(std::move(twin)),
      X_HR_(X_HR),
      base_frame_(std::move(base_frame)),
      tolerance_m_(tolerance_m),
      tolerance_rad_(tolerance_rad) {
  links_.push_back({tf_prefix + twin_->getBaseLink(), -1, false});
  for (int i = 0; i < twin_->getNumJoints(); ++i) {
    links_.push_back({tf_prefix + twin_->getJoint(i).child_link, i, false});
  }
  if (twin_->getTipLink() != twin_->getJoints().back().child_link) {
    links_.push_back({tf_prefix + twin_->getTipLink(), twin_->getNumJoints() - 1, true});
  }
}

void TwinChecks::onJointState(const sensor_msgs_msg_dds__JointState_& m) {
  const int n = twin_->getNumJoints();
  if (static_cast<int>(m.name_._length) != n || static_cast<int>(m.position_._length) != n) {
    joint_states_.fail("JointState with " + std::to_string(m.name_._length) + " names and " +
                       std::to_string(m.position_._length) + " positions; the twin has " +
                       std::to_string(n) + " joints");
    return;
  }
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) {
    const std::string name = m.name_._buffer[i] ? m.name_._buffer[i] : "";
    if (name != twin_->getJoint(i).name) {
      joint_states_.fail("JointState name " + std::to_string(i) + " is '" + name +
                         "'; the twin's joint is '" + twin_->getJoint(i).name + "'");
      return;
    }
    q[i] = m.position_._buffer[i];
    if (!std::isfinite(q[i])) {
      joint_states_.fail("JointState position of '" + name + "' is not finite");
      return;
    }
  }
  joint_states_.pass();
  recent_q_.push_front(std::move(q));
  if (recent_q_.size() > kRecentJointStates) recent_q_.pop_back();
  retryPending();
}

TwinChecks::TfPoses TwinChecks::composeTf(const tf2_msgs_msg_dds__TFMessage_& m) const {
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parent_of;
  for (std::uint32_t i = 0; i < m.transforms_._length; ++i) {
    const geometry_msgs_msg_dds__TransformStamped_& t = m.transforms_._buffer[i];
    parent_of[t.child_frame_id_ ? t.child_frame_id_ : ""] = {
        t.header_.frame_id_ ? t.header_.frame_id_ : "", toIsometry(t.transform_)};
  }
  TfPoses out;
  for (const TwinLink& link : links_) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    std::string frame = link.frame;
    for (std::size_t depth = 0; frame != base_frame_; ++depth) {
      const auto it = parent_of.find(frame);
      if (it == parent_of.end() || depth > parent_of.size()) {
        out.error = "/tf has no path from '" + link.frame + "' to '" + base_frame_ +
                    "' (stops at '" + frame + "')";
        return out;
      }
      X = it->second.second * X;
      frame = it->second.first;
    }
    out.X_H_link.push_back(X);
  }
  return out;
}

std::string TwinChecks::compare(const TfPoses& tf, const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Isometry3d> X_RC = twin_->calcBodyPoses(q);
  for (std::size_t k = 0; k < links_.size(); ++k) {
    const TwinLink& link = links_[k];
    Eigen::Isometry3d X_H = X_HR_;
    if (link.body >= 0) X_H = X_H * X_RC[static_cast<std::size_t>(link.body)];
    if (link.tip) X_H = X_H * twin_->getX_CE();
    const double dp = (tf.X_H_link[k].translation() - X_H.translation()).norm();
    const double dr = Eigen::AngleAxisd(tf.X_H_link[k].linear() * X_H.linear().transpose()).angle();
    if (dp > tolerance_m_ || dr > tolerance_rad_) {
      std::ostringstream s;
      s << "/tf puts '" << link.frame << "' " << dp << " m and " << dr
        << " rad from where the twin's FK at the JointState and X_HR put it";
      return s.str();
    }
  }
  return "";
}

void TwinChecks::onTf(const tf2_msgs_msg_dds__TFMessage_& m) {
  TfPoses tf = composeTf(m);
  if (!tf.error.empty()) {
    tf_.fail(tf.error);
    return;
  }
  for (const Eigen::VectorXd& q : recent_q_) {
    if (compare(tf, q).empty()) {
      tf_.pass();
      return;
    }
  }
  pending_.push_back(std::move(tf));  // its JointState may come next (another topic)
}

void TwinChecks::retryPending() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    const std::string why = compare(*it, recent_q_.front());
    if (why.empty()) {
      tf_.pass();
      it = pending_.erase(it);
    } else if (++it->unmatched > kMaxTfWait) {
      tf_.fail(why + " (no JointState among the last " + std::to_string(kMaxTfWait) +
               " matches it)");
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

void TwinChecks::onDescription(const std_msgs_msg_dds__String_& m) {
  try {
    ChainSpec chain;
    chain.base_link = twin_->getBaseLink();
    chain.tip_link = twin_->getTipLink();
    const RobotModel parsed =
        loadRobotModelFromString(m.data_ ? m.data_ : "", "the robot description", chain);
    if (parsed.getNumJoints() != twin_->getNumJoints()) {
      description_.fail("the robot description's chain has " +
                        std::to_string(parsed.getNumJoints()) + " joints; the twin has " +
                        std::to_string(twin_->getNumJoints()));
      return;
    }
    for (int i = 0; i < parsed.getNumJoints(); ++i) {
      if (parsed.getJoint(i).name != twin_->getJoint(i).name) {
        description_.fail("the robot description's joint " + std::to_string(i) + " is '" +
                          parsed.getJoint(i).name + "'; the twin's is '" + twin_->getJoint(i).name +
                          "'");
        return;
      }
    }
    description_.pass();
  } catch (const std::exception& e) {
    description_.fail(std::string("the robot description does not parse: ") + e.what());
  }
}

}  // namespace haptictwin::peer
