// The benchmarks' yardstick is only worth its ratios if MuJoCo simulates the same twin: the
// generated URDF carries our artificial inertia and damping, free motion agrees with the
// reference engine (the difference is Euler against RK4: it shrinks tenfold with dt), pushed
// joints stay near their limits, and a step allocates nothing.
#include <gtest/gtest.h>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "mujoco_twin.hpp"

namespace haptictwin {
namespace {

TEST(MujocoTwin, UrdfCarriesTheMujocoBlockInertiaAndDamping) {
  const RobotModel model = loadBuiltinModel("panda");
  TwinParameters p;
  p.d_joint = 0.625;
  p.m_main_kg = 31.5;
  const std::string urdf = bench::makeMujocoUrdf(model, p);
  EXPECT_NE(urdf.find("<compiler discardvisual=\"true\" fusestatic=\"false\""), std::string::npos);
  EXPECT_NE(urdf.find("damping=\"0.625"), std::string::npos);
  EXPECT_NE(urdf.find("value=\"31.5"), std::string::npos);
  EXPECT_EQ(urdf.find("<visual"), std::string::npos);
  EXPECT_EQ(urdf.find("<collision"), std::string::npos);
}

// Largest joint difference after 0.3 s of a constant small wrench, relative to the motion.
double relativeFreeMotionDifference(const std::string& name, double dt) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(name));
  const Eigen::VectorXd q0 = getHomeConfiguration(getBuiltinModel(name), *model);
  bench::MujocoTwin mj(*model, TwinParameters{}, dt, q0);
  auto ref = makeReferenceEngine(model, TwinParameters{});
  ref->setState(0.0, q0, Eigen::VectorXd::Zero(model->getNumJoints()));
  Vector6d w;
  w << 5, 0, 0, 0, 0, 0.2;
  const int steps = static_cast<int>(std::lround(0.3 / dt));
  for (int k = 0; k < steps; ++k) {
    mj.step(w);
    ref->step(dt, w);
  }
  const double motion = (ref->getQ() - q0).cwiseAbs().maxCoeff();
  EXPECT_GT(motion, 1e-3) << name << ": the wrench must move the arm";
  EXPECT_LT((mj.calcX_RE().translation() - ref->getX_RE().translation()).norm(), 1e-4) << name;
  return (mj.getQ() - ref->getQ()).cwiseAbs().maxCoeff() / motion;
}

class MujocoFreeMotion : public ::testing::TestWithParam<std::string> {};

TEST_P(MujocoFreeMotion, AgreesWithTheReferenceEngine) {
  const double at_1ms = relativeFreeMotionDifference(GetParam(), 1e-3);
  const double at_100us = relativeFreeMotionDifference(GetParam(), 1e-4);
  std::cout << "[ mujoco   ] " << GetParam() << ": max |dq| / motion " << at_1ms << " at dt 1 ms, "
            << at_100us << " at 0.1 ms\n";
  EXPECT_LT(at_1ms, 0.01);
  EXPECT_LT(at_100us, 0.25 * at_1ms) << "first-order convergence expected";
}

INSTANTIATE_TEST_SUITE_P(EveryModel, MujocoFreeMotion, ::testing::ValuesIn(listBuiltinModels()));

TEST(MujocoTwin, HoldsPushedJointsNearTheirLimitsWithoutAllocating) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  bench::MujocoTwin mj(*model, TwinParameters{}, 1e-3,
                       getHomeConfiguration(getBuiltinModel("panda"), *model));
  Vector6d push;
  push << 40, 0, -40, 0, 3, 0;
  for (int k = 0; k < 2000; ++k) mj.step(push);
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 1000; ++k) mj.step(push);
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_GE(mj.getNumLimitsActive(), 1);
  double worst = 0.0;
  for (int i = 0; i < model->getNumJoints(); ++i) {
    worst = std::max(
        {worst, mj.getQ()[i] - model->getJoint(i).upper, model->getJoint(i).lower - mj.getQ()[i]});
  }
  EXPECT_LT(worst, 1e-2) << "penetration (rad) of MuJoCo's soft limits under a held push";
}

}  // namespace
}  // namespace haptictwin
