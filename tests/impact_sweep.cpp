#include "impact_sweep.hpp"

#include <algorithm>
#include <random>

#include "haptictwin/model/builtin_models.hpp"
#include "test_support.hpp"

namespace haptictwin::test {

SweepResult sweepImpacts(const SimbodySolverOptions& options, int states, unsigned seed) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  auto engine = makeSimbodyEngine(model, TwinParameters{}, options);
  const int n = model->getNumJoints();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SweepResult r;
  for (int k = 0; k < states; ++k) {
    Eigen::VectorXd q = randomConfiguration(*model, rng);
    Eigen::VectorXd qd(n);
    for (int i = 0; i < n; ++i) qd[i] = 4.0 * u(rng) - 2.0;
    std::vector<int> joints(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) joints[static_cast<size_t>(i)] = i;
    std::shuffle(joints.begin(), joints.end(), rng);
    const int m = 1 + k % 4;
    std::vector<double> into_sign(static_cast<size_t>(n), 0.0);
    for (int c = 0; c < m; ++c) {
      const int i = joints[static_cast<size_t>(c)];
      const bool upper = u(rng) < 0.5;
      q[i] = upper ? model->getJoint(i).upper : model->getJoint(i).lower;
      into_sign[static_cast<size_t>(i)] = upper ? 1.0 : -1.0;
      qd[i] = into_sign[static_cast<size_t>(i)] * (0.1 + 1.9 * u(rng));
    }
    engine->setState(0.0, q, qd);
    engine->step(1e-9, Vector6d::Zero());
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
      worst = std::max(worst, into_sign[static_cast<size_t>(i)] * engine->getQd()[i]);
    }
    ++r.states;
    if (worst > 1e-6) {
      ++r.still_closing;
      r.worst = std::max(r.worst, worst);
    }
  }
  return r;
}

}  // namespace haptictwin::test
