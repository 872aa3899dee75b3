// RobotModel on its own: validation, default configuration, configuration checks.
#include <gtest/gtest.h>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {
namespace {

Joint revolute(const std::string& name, double lower, double upper) {
  Joint j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.lower = lower;
  j.upper = upper;
  return j;
}

TEST(RobotModel, RejectsBadChains) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(RobotModel("r", "src", "a", "b", 1.0, {}, I), ModelError);
  EXPECT_THROW(RobotModel("r", "src", "a", "b", 1.0, {revolute("j", 1.0, -1.0)}, I), ModelError);
  Joint bad_axis = revolute("j", -1, 1);
  bad_axis.axis = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(RobotModel("r", "src", "a", "b", 1.0, {bad_axis}, I), ModelError);
  EXPECT_THROW(RobotModel("r", "src", "a", "b", 0.0, {revolute("j", -1, 1)}, I), ModelError);
}

// Expects the constructor to throw ModelError whose text contains `needle`.
void expectRefused(const std::vector<Joint>& joints, const std::string& needle, double scale = 1.0,
                   const Eigen::Isometry3d& X_CE = Eigen::Isometry3d::Identity()) {
  try {
    RobotModel("r", "src", "a", "b", scale, joints, X_CE);
    ADD_FAILURE() << "expected ModelError with '" << needle << "'";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(RobotModel, RejectsMagnitudesThatWouldOverflowTheKinematics) {
  Joint far = revolute("far", -1, 1);
  far.X_PJ.translation() = Eigen::Vector3d(1e300, 0, 0);
  expectRefused({far}, "joint 'far': origin distance 1e+300 m");
  expectRefused({revolute("j", -1, 1)}, "scale must be a finite number in [0.001, 1000]", 1e300);
  expectRefused({revolute("j", -1e300, 1)}, "rad, the bound on a revolute joint's range");
  expectRefused({revolute("j", 0.25, 0.25)}, "empty range [0.25, 0.25]");
  Eigen::Isometry3d X_CE = Eigen::Isometry3d::Identity();
  X_CE.translation() = Eigen::Vector3d(0, 0, 600);
  Joint mid = revolute("mid", -1, 1);
  mid.X_PJ.translation() = Eigen::Vector3d(0, 0, 600);
  expectRefused({mid}, "reach", 1.0, X_CE);  // 1200 m in all, each part below 1000 m
  Joint slide = revolute("slide", -1e4, 1);
  slide.type = JointType::kPrismatic;
  expectRefused({slide}, "lower limit -10000 m (after scale) exceeds 1000 m");
}

TEST(RobotModel, DefaultConfigurationIsZeroOrMidRange) {
  const RobotModel m("r", "src", "a", "b", 1.0,
                     {revolute("j1", -1, 1), revolute("j2", 0.5, 1.5), revolute("j3", -3, -1)},
                     Eigen::Isometry3d::Identity());
  const Eigen::VectorXd q = m.getDefaultConfiguration();
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(q[1], 1.0);
  EXPECT_DOUBLE_EQ(q[2], -2.0);
  EXPECT_NO_THROW(m.checkConfiguration(q));
}

TEST(RobotModel, CheckConfigurationRejectsOrClamps) {
  const RobotModel m("r", "src", "a", "b", 1.0, {revolute("j1", -1, 1), revolute("j2", -1, 1)},
                     Eigen::Isometry3d::Identity());
  Eigen::VectorXd q(2);
  q << 0.2, 1.25;
  try {
    m.checkConfiguration(q);
    FAIL();
  } catch (const ConfigurationError& e) {
    EXPECT_NE(std::string(e.what()).find("'j2'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1.25"), std::string::npos) << e.what();
  }
  const Eigen::VectorXd c = m.checkConfiguration(q, OutOfLimits::kClamp);
  EXPECT_DOUBLE_EQ(c[0], 0.2);
  EXPECT_DOUBLE_EQ(c[1], 1.0);
  EXPECT_THROW(m.checkConfiguration(Eigen::VectorXd::Zero(3)), ConfigurationError);
}

}  // namespace
}  // namespace haptictwin
