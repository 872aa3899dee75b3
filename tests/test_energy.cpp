// Zero input: the kinetic energy never increases and decays to rest, on every model, starting
// from random states with random velocities (impacts with the limits included).
#include <gtest/gtest.h>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

class Energy : public ::testing::TestWithParam<std::string> {};

TEST_P(Energy, NeverIncreasesAndDecaysToRestWithoutInput) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel(GetParam()));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> speed(-1.5, 1.5);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(*model, rng);
    Eigen::VectorXd qd(q.size());
    for (int i = 0; i < qd.size(); ++i) {
      const bool prismatic = model->getJoint(i).type == JointType::kPrismatic;
      qd[i] = speed(rng) * (prismatic ? model->getScale() * 0.2 : 1.0);
    }
    engine->setState(0.0, q, qd);
    const double ke0 = engine->calcKineticEnergy();
    ASSERT_GT(ke0, 0.0);
    double ke_prev = ke0;
    for (int step = 0; step < 40000; ++step) {  // 40 s at 1 ms
      engine->step(1e-3, Vector6d::Zero());
      const double ke = engine->calcKineticEnergy();
      ASSERT_LE(ke, ke_prev * (1.0 + 1e-12) + 1e-300) << "trial " << trial << " step " << step;
      ke_prev = ke;
    }
    EXPECT_LT(ke_prev, 1e-10 * ke0) << "trial " << trial;
    EXPECT_LT(engine->getQd().norm(), 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryModel, Energy, ::testing::ValuesIn(test::modelNames()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace haptictwin
