// Forward kinematics of the Simbody twin against an independent composition of the URDF
// transforms (tests/test_support.cpp parses the joints itself), and the Jacobian against finite
// differences of that forward kinematics. Every model in models/ and, when ../shared is there,
// every chain of the corpus manifest.
#include <gtest/gtest.h>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/urdf_loader.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

using Chain = test::ChainCase;

// Every chain of test::allChains(), and the models in models/ once more at scale 0.37, so that
// scaling goes through too.
std::vector<Chain> allChains() {
  std::vector<Chain> chains = test::allChains();
  for (const std::string& name : test::modelNames()) {
    chains.push_back({name + "_scaled", test::modelPath(name), "", "", 0.37});
  }
  return chains;
}

double rotationAngle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
}

TEST(Kinematics, SimbodyPoseMatchesDirectUrdfComposition) {
  std::mt19937 rng(1);
  for (const Chain& c : allChains()) {
    SCOPED_TRACE(c.path + " scale " + std::to_string(c.scale));
    auto model =
        std::make_shared<const RobotModel>(loadRobotModel(c.path, {c.base, c.tip, c.scale}));
    auto engine = makeSimbodyEngine(model, TwinParameters{});
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = test::randomConfiguration(*model, rng);
      engine->setState(0.0, q, Eigen::VectorXd::Zero(q.size()));
      std::vector<std::pair<std::string, double>> q_by_name;
      for (int i = 0; i < model->getNumJoints(); ++i) {
        q_by_name.emplace_back(model->getJoint(i).name, q[i]);
      }
      const Eigen::Isometry3d ref =
          test::referenceFk(c.path, model->getBaseLink(), model->getTipLink(), c.scale, q_by_name);
      const Eigen::Isometry3d& sim = engine->getX_RE();
      EXPECT_LT((sim.translation() - ref.translation()).norm(),
                1e-12 * (1 + ref.translation().norm()));
      EXPECT_LT(rotationAngle(sim.linear().transpose() * ref.linear()), 1e-12);
      EXPECT_TRUE(model->calcX_RE(q).isApprox(ref, 1e-12));
    }
  }
}

TEST(Kinematics, JacobianMatchesFiniteDifferencesOfThePose) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (const Chain& c : allChains()) {
    SCOPED_TRACE(c.path);
    auto model =
        std::make_shared<const RobotModel>(loadRobotModel(c.path, {c.base, c.tip, c.scale}));
    auto engine = makeSimbodyEngine(model, TwinParameters{});
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd q = test::randomConfiguration(*model, rng);
      // Keep q +- h inside the limits.
      q = q.cwiseMax((model->getLowerLimits().array() + 2 * h).matrix());
      q = q.cwiseMin((model->getUpperLimits().array() - 2 * h).matrix());
      engine->setState(0.0, q, Eigen::VectorXd::Zero(q.size()));
      const Jacobian J = engine->calcJacobian();
      for (int i = 0; i < model->getNumJoints(); ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Eigen::Isometry3d Xp = model->calcX_RE(qp), Xm = model->calcX_RE(qm);
        const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
        const Eigen::AngleAxisd dR(Xp.linear() * Xm.linear().transpose());
        const Eigen::Vector3d w = dR.angle() * dR.axis() / (2 * h);
        EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-6 * (1 + v.norm())) << "joint " << i;
        EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-6) << "joint " << i;
      }
    }
  }
}

TEST(Kinematics, MassMatrixIsSymmetricPositiveDefiniteAndGivesKineticEnergy) {
  std::mt19937 rng(3);
  for (const std::string& name : test::modelNames()) {
    SCOPED_TRACE(name);
    auto model = std::make_shared<const RobotModel>(loadRobotModel(test::modelPath(name)));
    auto engine = makeSimbodyEngine(model, TwinParameters{});
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = test::randomConfiguration(*model, rng);
      const Eigen::VectorXd qd = test::randomUnitBox(q.size(), rng);
      engine->setState(0.0, q, qd);
      const Eigen::MatrixXd H = engine->calcMassMatrix();
      EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(H).info(), Eigen::Success);
      EXPECT_NEAR(engine->calcKineticEnergy(), 0.5 * qd.dot(H * qd), 1e-10 * (1 + H.norm()));
    }
  }
}

}  // namespace
}  // namespace haptictwin
