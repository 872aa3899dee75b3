// Bad robot descriptions and start configurations: each a clear exception naming the cause.
#include <gtest/gtest.h>

#include <filesystem>

#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "haptictwin/twin.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

// Expects loadRobotModel(path) to throw ModelError whose text contains every needle.
void expectModelError(const std::string& path, const ChainSpec& spec,
                      const std::vector<std::string>& needles) {
  try {
    loadRobotModel(path, spec);
    FAIL() << "expected ModelError for " << path;
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    for (const std::string& needle : needles) {
      EXPECT_NE(msg.find(needle), std::string::npos) << "'" << needle << "' not in: " << msg;
    }
  }
}

std::string oneJoint(const std::string& joint_body, const std::string& type = "revolute") {
  return "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n"
         "  <joint name=\"j\" type=\"" +
         type + "\">\n    <parent link=\"a\"/><child link=\"b\"/>\n" + joint_body +
         "\n  </joint>\n</robot>\n";
}

TEST(UrdfErrors, TruncatedFileNamesFileAndLine) {
  const std::string full = test::readFile(test::modelPath("panda"));
  const std::string path = test::writeTempFile("truncated.urdf", full.substr(0, full.size() / 2));
  expectModelError(path, {}, {path + ":", "malformed XML"});
}

TEST(UrdfErrors, LowerAboveUpperNamesFileLineJointAndValues) {
  const std::string path = test::writeTempFile(
      "lower_upper.urdf", oneJoint("    <limit lower=\"1.5\" upper=\"-0.5\" effort=\"1\" "
                                   "velocity=\"1\"/>"));
  expectModelError(path, {}, {path + ":4:", "joint 'j'", "1.5", "-0.5", "lower"});
}

TEST(UrdfErrors, RevoluteWithoutLimitsIsAnError) {
  const std::string path =
      test::writeTempFile("no_limits.urdf", oneJoint("    <axis xyz=\"0 0 1\"/>"));
  expectModelError(path, {}, {path + ":4:", "joint 'j'", "<limit"});
}

TEST(UrdfErrors, ZeroAxisOnAMovableJointIsAnError) {
  const std::string path =
      test::writeTempFile("zero_axis.urdf", oneJoint("    <axis xyz=\"0 0 0\"/><limit lower=\"-1\" "
                                                     "upper=\"1\" effort=\"1\" velocity=\"1\"/>"));
  expectModelError(path, {}, {path, "joint 'j'", "axis"});
}

TEST(UrdfErrors, FloatingJointInTheChainIsAnError) {
  const std::string path = test::writeTempFile("floating.urdf", oneJoint("", "floating"));
  expectModelError(path, {}, {path, "joint 'j'", "floating"});
}

TEST(UrdfErrors, MimicJointInTheChainIsRejected) {
  const std::string xml = R"(<robot name="m">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1"/></joint>
</robot>)";
  const std::string path = test::writeTempFile("mimic.urdf", xml);
  expectModelError(path, {}, {path + ":5:", "joint 'j2'", "mimic"});
}

TEST(UrdfErrors, UnknownTipLinkIsNamedAndTheLinksListed) {
  expectModelError(test::modelPath("panda"), {"", "no_such_link", 1.0},
                   {"panda.urdf", "tip link 'no_such_link'", "panda_link0"});
}

TEST(UrdfErrors, TipNotBelowBaseIsAnError) {
  expectModelError(test::modelPath("panda"), {"panda_link5", "panda_link2", 1.0},
                   {"'panda_link2'", "not below", "'panda_link5'"});
}

TEST(UrdfErrors, MissingAndEmptyFiles) {
  expectModelError("/nonexistent/robot.urdf", {}, {"/nonexistent/robot.urdf", "cannot open"});
  expectModelError(test::writeTempFile("empty.urdf", "  \n"), {}, {"empty.urdf", "empty"});
}

TEST(UrdfErrors, NotARobotAndBadScale) {
  expectModelError(test::writeTempFile("html.urdf", "<html></html>"), {}, {"not a URDF"});
  expectModelError(test::modelPath("panda"), {"", "", -1.0}, {"scale", "-1"});
}

TEST(UrdfErrors, CorpusErrorRowIsRejectedWithAClearMessage) {
  const std::string shared = test::sharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is not present";
  const std::string path = shared + "/urdf-corpus/spot_arm_fragment.urdf";
  expectModelError(path, {"base_arm_link", "finger", 1.0}, {path, "invalid URDF"});
}

TEST(StartConfiguration, OutsideLimitsIsAnErrorNamingJointAndValue) {
  auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath("panda")));
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[3] = 0.5;  // panda_joint4 range is [-3.0718, -0.0698]
  try {
    Twin twin(model, TwinParameters{}, TwinPlacement{}, q);
    FAIL() << "expected ConfigurationError";
  } catch (const ConfigurationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("panda_joint4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("-0.0698"), std::string::npos) << msg;
  }
}

TEST(StartConfiguration, ClampingOnRequestStartsAtTheLimitAtRest) {
  auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath("panda")));
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[3] = 0.5;
  Twin twin(model, TwinParameters{}, TwinPlacement{}, q, OutOfLimits::kClamp);
  EXPECT_DOUBLE_EQ(twin.getQ()[3], model->getJoint(3).upper);
  EXPECT_EQ(twin.getLimitStates()[3], LimitState::kAtUpper);
  EXPECT_EQ(twin.getQd().norm(), 0.0);
  // No jump: the first step with zero wrench keeps the setpoint where it started.
  const Eigen::Isometry3d start = twin.getX_HF_setpoint();
  twin.step(1e-3, Vector6d::Zero());
  EXPECT_LT((twin.getX_HF_setpoint().translation() - start.translation()).norm(), 1e-12);
}

TEST(StartConfiguration, WrongSizeAndNaNAreErrors) {
  auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath("scara")));
  EXPECT_THROW(Twin(model, TwinParameters{}, TwinPlacement{}, Eigen::VectorXd::Zero(3)),
               ConfigurationError);
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[1] = std::nan("");
  EXPECT_THROW(Twin(model, TwinParameters{}, TwinPlacement{}, q), ConfigurationError);
}

}  // namespace
}  // namespace haptictwin
