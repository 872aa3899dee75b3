// The Simbody in use is our Release build: Debian's libsimbody-dev (built without NDEBUG)
// prints debug text to stdout on every step with an engaged stop. Here a joint is pushed into
// its limit for 200 steps with stdout redirected to a file, which must stay empty.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

TEST(SimbodyRelease, SteppingAnEngagedStopWritesNothingToStdout) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  auto engine = makeSimbodyEngine(model, TwinParameters{});
  Eigen::VectorXd q = model->getDefaultConfiguration();
  q[2] = model->getJoint(2).upper;  // the quill at its lower end stop
  engine->setState(0.0, q, Eigen::VectorXd::Zero(q.size()));
  Vector6d w = Vector6d::Zero();
  w[2] = -30.0;  // pushes the quill (axis 0 0 -1) further into its stop

  const std::string path = test::writeTempFile("stdout.txt", "");
  std::fflush(stdout);
  const int saved = ::dup(1);
  ASSERT_GE(saved, 0);
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  ::dup2(::fileno(f), 1);
  int engaged_steps = 0;
  for (int k = 0; k < 200; ++k) {
    engine->step(1e-3, w);
    if (engine->getLimitStates()[2] == LimitState::kAtUpper) ++engaged_steps;
  }
  std::cout.flush();
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  std::fclose(f);

  EXPECT_EQ(engaged_steps, 200);
  EXPECT_EQ(test::readFile(path), "");
}

}  // namespace
}  // namespace haptictwin
