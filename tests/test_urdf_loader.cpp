// URDF -> RobotModel: chain selection, fixed-joint merging, axes, limits, scaling.
#include <gtest/gtest.h>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/urdf_loader.hpp"

namespace haptictwin {
namespace {

// base -(fixed, z+0.1)- l0 -(revolute j1 about z, x+0.5)- l1 -(fixed, x+0.2)- l2
//   -(prismatic j2 along 0 0 2, limits 0..0.3)- l3 -(fixed, z+0.05)- tool
// plus a <transmission> whose <joint> must be ignored.
const char* kChain = R"(<?xml version="1.0"?>
<robot name="chain">
  <link name="base"/><link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="tool"/>
  <joint name="f0" type="fixed"><parent link="base"/><child link="l0"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="2.0" effort="10" velocity="3"/></joint>
  <joint name="f1" type="fixed"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 0 0"/></joint>
  <joint name="j2" type="prismatic"><parent link="l2"/><child link="l3"/>
    <axis xyz="0 0 2"/><limit lower="0" upper="0.3" effort="5" velocity="0.5"/></joint>
  <joint name="f2" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.05"/></joint>
  <transmission name="t"><joint name="j1"><hardwareInterface>x</hardwareInterface></joint>
  </transmission>
</robot>)";

TEST(UrdfLoader, DefaultsToRootAndSingleLeafAndMergesFixedJoints) {
  const RobotModel m = loadRobotModelFromString(kChain, "chain.urdf");
  EXPECT_EQ(m.getBaseLink(), "base");
  EXPECT_EQ(m.getTipLink(), "tool");
  ASSERT_EQ(m.getNumJoints(), 2);
  EXPECT_EQ(m.getJoint(0).name, "j1");
  EXPECT_EQ(m.getJoint(1).name, "j2");
  // f0 merged into j1's origin, f1 into j2's, f2 into the tip transform.
  EXPECT_TRUE(m.getJoint(0).X_PJ.translation().isApprox(Eigen::Vector3d(0.5, 0, 0.1)));
  EXPECT_TRUE(m.getJoint(1).X_PJ.translation().isApprox(Eigen::Vector3d(0.2, 0, 0)));
  EXPECT_TRUE(m.getX_CE().translation().isApprox(Eigen::Vector3d(0, 0, 0.05)));
}

TEST(UrdfLoader, NormalisesAxesAndKeepsLimits) {
  const RobotModel m = loadRobotModelFromString(kChain, "chain.urdf");
  EXPECT_EQ(m.getJoint(1).type, JointType::kPrismatic);
  EXPECT_TRUE(m.getJoint(1).axis.isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_DOUBLE_EQ(m.getJoint(0).lower, -1.5);
  EXPECT_DOUBLE_EQ(m.getJoint(0).upper, 2.0);
  EXPECT_DOUBLE_EQ(m.getJoint(1).upper, 0.3);
  EXPECT_DOUBLE_EQ(m.getJoint(0).velocity_limit, 3.0);
}

TEST(UrdfLoader, ScaleMultipliesTranslationsAndPrismaticLimitsOnly) {
  const RobotModel m = loadRobotModelFromString(kChain, "chain.urdf", {"", "", 0.1});
  EXPECT_DOUBLE_EQ(m.getScale(), 0.1);
  EXPECT_TRUE(m.getJoint(0).X_PJ.translation().isApprox(Eigen::Vector3d(0.05, 0, 0.01)));
  EXPECT_TRUE(m.getX_CE().translation().isApprox(Eigen::Vector3d(0, 0, 0.005)));
  EXPECT_DOUBLE_EQ(m.getJoint(0).upper, 2.0);  // revolute: unchanged
  EXPECT_NEAR(m.getJoint(1).upper, 0.03, 1e-15);
  EXPECT_NEAR(m.getJoint(1).velocity_limit, 0.05, 1e-15);
  // FK: at q = (0, 0.3 scaled) the tool is at 0.1 * (0.7, 0, 0.1 + 0.3 + 0.05).
  Eigen::VectorXd q(2);
  q << 0.0, 0.03;
  EXPECT_TRUE(m.calcX_RE(q).translation().isApprox(Eigen::Vector3d(0.07, 0, 0.045), 1e-14));
}

TEST(UrdfLoader, SubChainByBaseAndTip) {
  const RobotModel m = loadRobotModelFromString(kChain, "chain.urdf", {"l1", "l3", 1.0});
  ASSERT_EQ(m.getNumJoints(), 1);
  EXPECT_EQ(m.getJoint(0).name, "j2");
  EXPECT_TRUE(m.getJoint(0).X_PJ.translation().isApprox(Eigen::Vector3d(0.2, 0, 0)));
  EXPECT_TRUE(m.getX_CE().isApprox(Eigen::Isometry3d::Identity()));
}

const char* kTree = R"(<robot name="tree">
  <link name="base"/><link name="a"/><link name="left"/><link name="right"/>
  <joint name="ja" type="continuous"><parent link="base"/><child link="a"/></joint>
  <joint name="jl" type="revolute"><parent link="a"/><child link="left"/>
    <axis xyz="0 -1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jr" type="revolute"><parent link="a"/><child link="right"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

TEST(UrdfLoader, TreeNeedsATipAndListsTheCandidates) {
  try {
    loadRobotModelFromString(kTree, "tree.urdf");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tree.urdf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'left'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'right'"), std::string::npos) << msg;
  }
}

TEST(UrdfLoader, ContinuousJointsHaveNoLimitsAndMissingAxisIsX) {
  const RobotModel m = loadRobotModelFromString(kTree, "tree.urdf", {"", "right", 1.0});
  ASSERT_EQ(m.getNumJoints(), 2);
  EXPECT_EQ(m.getJoint(0).type, JointType::kContinuous);
  EXPECT_FALSE(m.getJoint(0).hasPositionLimits());
  EXPECT_TRUE(std::isinf(m.getLowerLimits()[0]));
  EXPECT_TRUE(m.getJoint(0).axis.isApprox(Eigen::Vector3d::UnitX()));  // no <axis>: 1 0 0
  const RobotModel left = loadRobotModelFromString(kTree, "tree.urdf", {"", "left", 1.0});
  EXPECT_TRUE(left.getJoint(1).axis.isApprox(Eigen::Vector3d(0, -1, 0)));  // negative kept
}

}  // namespace
}  // namespace haptictwin
