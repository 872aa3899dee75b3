// The test peer's own checks (tests/ros2_peer): what it asserts about the node's JointState, /tf
// and robot description, its IK residual and its latency percentiles, on hand-made messages, so
// that a peer which passed everything could not hide a broken device.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "damped_ik.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "latency_stats.hpp"
#include "twin_checks.hpp"

namespace haptictwin::peer {
namespace {

Eigen::Isometry3d someX_HR() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.6, -0.1, 0.3);
  X.linear() = Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

// A JointState or TFMessage whose strings and sequences point into this object.
struct Messages {
  explicit Messages(const RobotModel& model) : twin(model) {}
  const RobotModel& twin;
  std::vector<std::string> names, frames, parents;
  std::vector<char*> name_ptrs;
  std::vector<double> q;
  std::vector<geometry_msgs_msg_dds__TransformStamped_> transforms;

  sensor_msgs_msg_dds__JointState_ jointState(const Eigen::VectorXd& q_in) {
    names.clear();
    for (const Joint& j : twin.getJoints()) names.push_back(j.name);
    name_ptrs.clear();
    for (std::string& n : names) name_ptrs.push_back(n.data());
    q.assign(q_in.data(), q_in.data() + q_in.size());
    sensor_msgs_msg_dds__JointState_ m{};
    m.name_._length = m.name_._maximum = static_cast<std::uint32_t>(names.size());
    m.name_._buffer = name_ptrs.data();
    m.position_._length = m.position_._maximum = static_cast<std::uint32_t>(q.size());
    m.position_._buffer = q.data();
    return m;
  }

  // Every link with its pose in H: flat (all children of base_link) or as a chain.
  tf2_msgs_msg_dds__TFMessage_ tf(const Eigen::VectorXd& q_in, const Eigen::Isometry3d& X_HR,
                                  bool chain, const Eigen::Vector3d& offset_last = {0, 0, 0}) {
    std::vector<std::pair<std::string, Eigen::Isometry3d>> links = {{twin.getBaseLink(), X_HR}};
    const std::vector<Eigen::Isometry3d> X_RC = twin.calcBodyPoses(q_in);
    for (int i = 0; i < twin.getNumJoints(); ++i) {
      links.push_back({twin.getJoint(i).child_link, X_HR * X_RC[static_cast<std::size_t>(i)]});
    }
    links.push_back({twin.getTipLink(), X_HR * X_RC.back() * twin.getX_CE()});
    links.back().second.translation() += offset_last;
    frames.clear();
    parents.clear();
    for (std::size_t k = 0; k < links.size(); ++k) {
      frames.push_back("haptictwin/" + links[k].first);
      parents.push_back(chain && k > 0 ? frames[k - 1] : "base_link");
    }
    transforms.assign(links.size(), {});
    for (std::size_t k = 0; k < links.size(); ++k) {
      const Eigen::Isometry3d X =
          chain && k > 0 ? links[k - 1].second.inverse() * links[k].second : links[k].second;
      const Eigen::Quaterniond r(X.linear());
      auto& t = transforms[k];
      t.header_.frame_id_ = parents[k].data();
      t.child_frame_id_ = frames[k].data();
      t.transform_.translation_ = {X.translation().x(), X.translation().y(), X.translation().z()};
      t.transform_.rotation_ = {r.x(), r.y(), r.z(), r.w()};
    }
    tf2_msgs_msg_dds__TFMessage_ m{};
    m.transforms_._length = m.transforms_._maximum = static_cast<std::uint32_t>(transforms.size());
    m.transforms_._buffer = transforms.data();
    return m;
  }
};

class PeerChecks : public ::testing::Test {
 protected:
  std::shared_ptr<const RobotModel> twin =
      std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  TwinChecks checks{twin, someX_HR(), "base_link", "haptictwin/"};
  Messages msg{*twin};
  Eigen::VectorXd q = twin->getDefaultConfiguration();
};

TEST_F(PeerChecks, TheTwinsJointStateAndTfAsPlacedThroughX_HRPassFlatOrAsAChain) {
  checks.onJointState(msg.jointState(q));
  checks.onTf(msg.tf(q, someX_HR(), false));
  checks.onTf(msg.tf(q, someX_HR(), true));
  EXPECT_EQ(checks.jointStates().passed, 1u);
  EXPECT_EQ(checks.tf().passed, 2u) << checks.tf().first_failure;
  EXPECT_EQ(checks.tf().failed, 0u);
}

TEST_F(PeerChecks, ATfMessageArrivingBeforeItsJointStateWaitsForIt) {
  q[1] += 0.3;
  checks.onTf(msg.tf(q, someX_HR(), false));
  EXPECT_EQ(checks.getPendingTf(), 1u);
  checks.onJointState(msg.jointState(q));
  EXPECT_EQ(checks.tf().passed, 1u);
  EXPECT_EQ(checks.getPendingTf(), 0u);
}

TEST_F(PeerChecks, ALinkAMillimetreOffOrX_HRMissingFailsNamingTheFrame) {
  checks.onTf(msg.tf(q, someX_HR(), false, {0.001, 0, 0}));
  checks.onTf(msg.tf(q, Eigen::Isometry3d::Identity(), false));  // X_HR not applied
  for (int i = 0; i < 20; ++i) checks.onJointState(msg.jointState(q));
  EXPECT_EQ(checks.tf().passed, 0u);
  EXPECT_EQ(checks.tf().failed, 2u);
  EXPECT_NE(checks.tf().first_failure.find("'haptictwin/" + twin->getTipLink() + "'"),
            std::string::npos)
      << checks.tf().first_failure;
}

TEST_F(PeerChecks, ALinkMissingFromTfOrAFrameWithoutThePrefixFails) {
  tf2_msgs_msg_dds__TFMessage_ m = msg.tf(q, someX_HR(), false);
  m.transforms_._length -= 1;  // the tip
  checks.onTf(m);
  EXPECT_EQ(checks.tf().failed, 1u);
  EXPECT_NE(checks.tf().first_failure.find("no path"), std::string::npos);
  TwinChecks unprefixed(twin, someX_HR(), "base_link", "");
  unprefixed.onTf(msg.tf(q, someX_HR(), false));
  EXPECT_EQ(unprefixed.tf().failed, 1u);
}

TEST_F(PeerChecks, AJointStateNamingAnotherJointOrMissingOneFails) {
  sensor_msgs_msg_dds__JointState_ m = msg.jointState(q);
  msg.names[2] = "elbow";
  msg.name_ptrs[2] = msg.names[2].data();
  checks.onJointState(m);
  m = msg.jointState(q);
  m.position_._length -= 1;
  checks.onJointState(m);
  EXPECT_EQ(checks.jointStates().passed, 0u);
  EXPECT_EQ(checks.jointStates().failed, 2u);
  EXPECT_NE(checks.jointStates().first_failure.find("'elbow'"), std::string::npos);
}

TEST_F(PeerChecks, TheDescriptionMustBeTheTwinsUrdf) {
  std::string urdf = getBuiltinModel("panda").urdf;
  checks.onDescription({urdf.data()});
  EXPECT_EQ(checks.description().passed, 1u);
  std::string other = getBuiltinModel("ur16e").urdf, garbage = "<robot name='x'>";
  checks.onDescription({other.data()});
  checks.onDescription({garbage.data()});
  EXPECT_EQ(checks.description().failed, 2u);
  // The twin's links, but a joint named otherwise: loads, and is not the twin.
  std::string renamed = urdf;
  for (std::size_t at; (at = renamed.find("\"panda_joint4\"")) != std::string::npos;) {
    renamed.replace(at, 14, "\"panda_jointX\"");
  }
  TwinChecks fresh(twin, someX_HR(), "base_link", "haptictwin/");
  fresh.onDescription({renamed.data()});
  EXPECT_EQ(fresh.description().failed, 1u);
  EXPECT_NE(fresh.description().first_failure.find("'panda_jointX'"), std::string::npos)
      << fresh.description().first_failure;
}

TEST(PeerIk, ReachesAPoseOfTheUr16eFromHomeAndReportsTheResidualOfOneOutOfReach) {
  const BuiltinModel builtin = getBuiltinModel("ur16e");
  const RobotModel ur16e = loadBuiltinModel("ur16e");
  const Eigen::VectorXd home = getHomeConfiguration(builtin, ur16e);
  Eigen::VectorXd q_goal = home;
  q_goal[0] += 0.4;
  q_goal[2] -= 0.3;
  q_goal[4] += 0.2;
  DampedIk ik(ur16e, home);
  const IkResult r = ik.solve(ur16e.calcX_RE(q_goal), 200);
  EXPECT_LT(r.residual_m, 1e-9);
  EXPECT_LT(r.residual_rad, 1e-9);
  Eigen::Isometry3d far = ur16e.calcX_RE(home);
  far.translation() += Eigen::Vector3d(3.0, 0, 0);  // the UR16e reaches 0.9 m
  EXPECT_GT(ik.solve(far, 200).residual_m, 1.0);
}

TEST(PeerLatency, PercentilesAreNearestRankAndTheHistogramHoldsEverySample) {
  LatencyStats s(100);
  for (int us = 100; us >= 1; --us) s.add(us * 1000);
  s.add(-5);  // a clock step: counted apart
  const nlohmann::json j = s.toJson();
  EXPECT_EQ(j.at("count"), 100);
  EXPECT_EQ(j.at("negative"), 1);
  EXPECT_DOUBLE_EQ(j.at("p50_us").get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(j.at("p99_us").get<double>(), 99.0);
  EXPECT_DOUBLE_EQ(j.at("max_us").get<double>(), 100.0);
  std::uint64_t binned = 0;
  for (const auto& bin : j.at("histogram")) binned += bin.at(1).get<std::uint64_t>();
  EXPECT_EQ(binned, 100u);
}

}  // namespace
}  // namespace haptictwin::peer
