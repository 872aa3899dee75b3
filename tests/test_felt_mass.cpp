// The felt translational mass at E, Lambda_v = (J_v H^-1 J_v^T)^-1 (felt_mass.hpp): checked
// against the engine's own response to a push, bounded below by m_main, reported honestly at a
// singularity, and carried by the session summary.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "haptictwin/felt_mass.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/session_writer.hpp"
#include "haptictwin/twin.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

std::shared_ptr<const RobotModel> builtin(const std::string& name) {
  return std::make_shared<const RobotModel>(loadBuiltinModel(name));
}

Eigen::VectorXd home(const std::string& name, const RobotModel& model) {
  return getHomeConfiguration(getBuiltinModel(name), model);
}

Vector6d force(int axis, double f_N) {
  Vector6d w = Vector6d::Zero();
  w[axis] = f_N;
  return w;
}

// E's acceleration per unit force along `axis` from rest, from one engine step of dt: from rest
// the damping and the Coriolis forces are zero, so qd(dt) = dt H^-1 J^T f exactly and
// v_E(dt) / (dt f) is column `axis` of J_v H^-1 J_v^T, up to the change of J over the step.
Eigen::Vector3d accelerationPerNewton(const std::shared_ptr<const RobotModel>& model,
                                      const Eigen::VectorXd& q0, int axis, double dt_s) {
  Twin twin(model, TwinParameters{}, TwinPlacement{}, q0);
  const double f_N = 1.0;
  twin.step(dt_s, force(axis, f_N));
  return (twin.getEngine().calcJacobian() * twin.getQd()).head<3>() / (dt_s * f_N);
}

TEST(FeltMass, IsTheInverseOfTheAccelerationThePandaAtHomeGetsPerNewton) {
  auto model = builtin("panda");
  const Eigen::VectorXd q0 = home("panda", *model);
  const Twin twin(model, TwinParameters{}, TwinPlacement{}, q0);
  const FeltMass m = calcFeltMass(twin.getEngine());
  ASSERT_TRUE(m.bounded);
  const Eigen::Matrix3d A_model = m.Lambda_v_R.inverse();
  for (int axis = 0; axis < 3; ++axis) {
    // The measurement's error is the change of J over the step, of order dt^2 relative: the
    // difference between dt and dt/2 measures it (3/4 of the error at dt).
    const double dt = 1e-5;
    const Eigen::Vector3d a1 = accelerationPerNewton(model, q0, axis, dt);
    const Eigen::Vector3d a2 = accelerationPerNewton(model, q0, axis, dt / 2);
    const double tol = (4.0 / 3.0) * (a1 - a2).norm() + 1e-12 * a1.norm();
    EXPECT_LE((a1 - A_model.col(axis)).norm(), tol) << "axis " << axis;
    // What a push along the axis feels like: the force over the acceleration along it.
    const double felt_kg = 1.0 / a1[axis];
    const double felt_tol = felt_kg * felt_kg * tol;  // d(1/a) = da / a^2
    EXPECT_NEAR(m.along_R_kg[axis], felt_kg, felt_tol) << "axis " << axis;
  }
  // Heavier than m_main in every direction: the other bodies' m_other moves with E.
  EXPECT_GT(m.min_kg, TwinParameters{}.m_main_kg);
  EXPECT_GE(m.max_kg, m.along_R_kg.maxCoeff());
  EXPECT_LE(m.min_kg, m.along_R_kg.minCoeff());
  std::cout << "Panda at home: felt mass along x, y, z of R " << m.along_R_kg.transpose()
            << " kg; eigenvalues " << m.min_kg << " to " << m.max_kg << " kg\n";
}

TEST(FeltMass, IsNeverLighterThanMMainAnywhere) {
  // x^T J_v H^-1 J_v^T x <= |x|^2 / m_main because H >= m_main J_v^T J_v (the main body alone),
  // so every eigenvalue of Lambda_v is at least m_main, on any chain, anywhere.
  std::mt19937 rng(14);
  for (const std::string name : {"panda", "ur16e", "excavator", "scara"}) {
    auto model = builtin(name);
    Twin twin(model, TwinParameters{}, TwinPlacement{}, home(name, *model));
    for (int k = 0; k < 20; ++k) {
      twin.reset(test::randomConfiguration(*model, rng));
      const FeltMass m = calcFeltMass(twin.getEngine());
      // Rounding of the solve and the eigenvalues: n epsilon times the condition number of H.
      const Eigen::VectorXd h = twin.getEngine().calcMassMatrix().eigenvalues().real();
      const double rounding = 8.0 * static_cast<double>(h.size()) *
                              std::numeric_limits<double>::epsilon() * h.maxCoeff() / h.minCoeff();
      EXPECT_GE(m.min_kg, TwinParameters{}.m_main_kg * (1 - rounding)) << name << " sample " << k;
    }
  }
}

TEST(FeltMass, ASingularJacobianIsUnboundedNeverNaN) {
  // The SCARA stretched (q2 = 0): E cannot move radially, so no finite force accelerates it
  // that way.
  auto model = builtin("scara");
  Eigen::VectorXd q = home("scara", *model);
  q[1] = 0.0;
  const Twin twin(model, TwinParameters{}, TwinPlacement{}, q);
  const FeltMass m = calcFeltMass(twin.getEngine());
  EXPECT_FALSE(m.bounded);
  EXPECT_TRUE(std::isinf(m.max_kg));
  EXPECT_TRUE(std::isfinite(m.min_kg));
  EXPECT_FALSE(m.Lambda_v_R.array().isNaN().any());
  EXPECT_FALSE(m.along_R_kg.array().isNaN().any());
  // A Jacobian with no translational part at all: nothing finite anywhere, still no NaN.
  const FeltMass none = calcFeltMass(Eigen::MatrixXd::Identity(2, 2), Jacobian::Zero(6, 2));
  EXPECT_FALSE(none.bounded);
  EXPECT_TRUE(std::isinf(none.min_kg));
  EXPECT_FALSE(none.Lambda_v_R.array().isNaN().any());
  // A reachable axis keeps its finite mass beside an unreachable one: E moves along x only.
  Jacobian J = Jacobian::Zero(6, 1);
  J(0, 0) = 1.0;
  const FeltMass x_only = calcFeltMass(Eigen::MatrixXd::Constant(1, 1, 2.0), J);
  EXPECT_NEAR(x_only.along_R_kg[0], 2.0, 8 * 2.0 * std::numeric_limits<double>::epsilon());
  EXPECT_TRUE(std::isinf(x_only.along_R_kg[1]));
  EXPECT_TRUE(std::isinf(x_only.along_R_kg[2]));
  // Bad input is refused, not turned into a number.
  EXPECT_THROW(calcFeltMass(Eigen::MatrixXd::Constant(1, 1, -1.0), J), std::invalid_argument);
  EXPECT_THROW(calcFeltMass(Eigen::MatrixXd::Constant(1, 1, NAN), J), std::invalid_argument);
}

// E's speed along the push after t_s seconds of a constant force f_N along `axis`, from rest,
// for the twin linearised at its current state: H qdd + D qd = J^T w with H and J frozen, D =
// d_joint I + J^T diag(d_cart_p I, d_cart_theta I) J, solved exactly in the modes of (D, H).
// Its initial slope is Lambda_v^-1 f.
double predictSpeed(const Engine& engine, const TwinParameters& p, int axis, double f_N,
                    double t_s) {
  const Eigen::MatrixXd H = engine.calcMassMatrix();
  const Jacobian J = engine.calcJacobian();
  const Eigen::Index n = H.rows();
  Vector6d d_cart;
  d_cart << Eigen::Vector3d::Constant(p.d_cart_p_Nspm),
      Eigen::Vector3d::Constant(p.d_cart_theta_Nmsprad);
  const Eigen::MatrixXd D =
      p.d_joint * Eigen::MatrixXd::Identity(n, n) + J.transpose() * d_cart.asDiagonal() * J;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(D, H);
  const Eigen::MatrixXd& Phi = modes.eigenvectors();  // Phi^T H Phi = I
  const Eigen::VectorXd eta_in = Phi.transpose() * J.transpose() * force(axis, f_N);
  Eigen::VectorXd eta(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double lambda = modes.eigenvalues()[k];
    eta[k] = eta_in[k] / lambda * (1.0 - std::exp(-lambda * t_s));
  }
  return (J * (Phi * eta))[axis];
}

struct Push {
  double v_mps = 0.0;         // E's speed along the push at the end
  double coriolis_mps = 0.0;  // bound on what the Coriolis forces the prediction omits added
  double config_mps = 0.0;    // largest change of the prediction over the configurations met
};

Push push(const std::shared_ptr<const RobotModel>& model, const Eigen::VectorXd& q0, int axis,
          double f_N, double t_s, double dt_s) {
  const TwinParameters p;
  Twin twin(model, p, TwinPlacement{}, q0);
  const double v_start = predictSpeed(twin.getEngine(), p, axis, f_N, t_s);
  Push out;
  const auto steps = static_cast<int>(std::lround(t_s / dt_s));
  for (int k = 0; k < steps; ++k) {
    const Engine& e = twin.getEngine();
    // |J_v H^-1 c| dt: the most the Coriolis torques can change E's speed in this step.
    out.coriolis_mps +=
        (e.calcJacobian().topRows<3>() * e.calcMassMatrix().llt().solve(e.calcBiasTorques()))
            .norm() *
        dt_s;
    if (k % 100 == 0) {
      out.config_mps =
          std::max(out.config_mps, std::abs(predictSpeed(e, p, axis, f_N, t_s) - v_start));
    }
    twin.step(dt_s, force(axis, f_N));
  }
  out.config_mps = std::max(out.config_mps,
                            std::abs(predictSpeed(twin.getEngine(), p, axis, f_N, t_s) - v_start));
  out.v_mps = (twin.getEngine().calcJacobian() * twin.getQd())[axis];
  return out;
}

TEST(FeltMass, ATwentyNewtonPushOnThePandaFollowsTheFeltMassNotMMain) {
  auto model = builtin("panda");
  const Eigen::VectorXd q0 = home("panda", *model);
  const TwinParameters p;
  const double f_N = 20.0, dt = 1e-3;
  const Twin start(model, p, TwinPlacement{}, q0);
  // 0.1 s: the pose barely changes and the prediction is tight; 1 s: the figure, where
  // the pose has changed by some 20 cm and the tolerance grows with it.
  for (const double t_s : {0.1, 1.0}) {
    for (int axis = 0; axis < 3; ++axis) {
      const double v_pred = predictSpeed(start.getEngine(), p, axis, f_N, t_s);
      const Push a = push(model, q0, axis, f_N, t_s, dt);
      const Push b = push(model, q0, axis, f_N, t_s, dt / 2);
      // Tolerance: the step's first-order error (2x the dt vs dt/2 difference), the change of
      // the linear prediction over the configurations the push passed, the Coriolis bound.
      const double tol = 2.0 * std::abs(a.v_mps - b.v_mps) + a.config_mps + a.coriolis_mps;
      EXPECT_NEAR(a.v_mps, v_pred, tol) << "axis " << axis << ", " << t_s << " s";
      // The single-mass formula v = F/d (1 - exp(-t d/m_main)) over-predicts the speed.
      const double v_single =
          f_N / p.d_cart_p_Nspm * (1.0 - std::exp(-t_s * p.d_cart_p_Nspm / p.m_main_kg));
      EXPECT_GT(v_single - a.v_mps, t_s < 0.5 ? 3.0 * tol : 0.0) << "axis " << axis;
      std::cout << "axis " << axis << ": " << a.v_mps << " m/s after " << t_s << " s (predicted "
                << v_pred << " +- " << tol << "; single mass " << v_single << ")\n";
    }
  }
}

TEST(FeltMass, TheSessionSummaryReportsTheStartAndTheSampledRange) {
  auto model = builtin("panda");
  const Eigen::VectorXd q0 = home("panda", *model);
  Twin twin(model, TwinParameters{}, TwinPlacement{}, q0);
  SessionSummary summary(twin);
  const FeltMass start = calcFeltMass(twin.getEngine());
  ASSERT_TRUE(summary.hasStartFeltMass());
  EXPECT_EQ(summary.getStartFeltMass().min_kg, start.min_kg);
  EXPECT_EQ(summary.getFeltMassRange().samples, 1u);
  FeltMassRange expected;
  expected.add(start);
  const std::uint64_t steps = 3 * SessionSummary::kFeltMassSampleSteps + 7;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    twin.step(1e-3, force(1, 30.0));
    summary.add(twin);
    summary.sampleFeltMass(twin);
    if (k % SessionSummary::kFeltMassSampleSteps == 0) expected.add(calcFeltMass(twin.getEngine()));
  }
  EXPECT_EQ(summary.getFeltMassRange().samples, 4u);
  EXPECT_EQ(summary.getFeltMassRange().min_kg, expected.min_kg);
  EXPECT_EQ(summary.getFeltMassRange().max_kg, expected.max_kg);
  EXPECT_LT(expected.min_kg, start.min_kg);  // the push changed the pose and so the feel

  std::ostringstream text, json;
  summary.printText(text);
  summary.printJson(json);
  EXPECT_NE(text.str().find("felt mass  "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("over the session (4 samples)"), std::string::npos) << text.str();
  const Json felt = Json::parse(json.str()).at("felt_mass");
  EXPECT_EQ(felt.at("start").at("min_kg").get<double>(), start.min_kg);  // round-trips exactly
  EXPECT_EQ(felt.at("start").at("along_R_kg").size(), 3u);
  EXPECT_EQ(felt.at("session").at("min_kg").get<double>(), expected.min_kg);
  EXPECT_EQ(felt.at("session").at("max_kg").get<double>(), expected.max_kg);
  EXPECT_EQ(felt.at("session").at("samples"), 4);

  // A singular start is "unbounded" in both, never inf or NaN.
  auto scara = builtin("scara");
  Eigen::VectorXd q = home("scara", *scara);
  q[1] = 0.0;
  const Twin stretched(scara, TwinParameters{}, TwinPlacement{}, q);
  const SessionSummary singular(stretched);
  std::ostringstream text2, json2;
  singular.printText(text2);
  singular.printJson(json2);
  EXPECT_NE(text2.str().find("to unbounded kg at the start pose"), std::string::npos)
      << text2.str();
  // nlohmann would write an infinity as null; the summary says "unbounded" instead.
  const Json start2 = Json::parse(json2.str()).at("felt_mass").at("start");
  EXPECT_EQ(start2.at("max_kg"), "unbounded") << json2.str();
  EXPECT_TRUE(start2.at("min_kg").is_number()) << json2.str();
  // The one null is the documented unmeasured allocations_per_step (no steps here).
  Json all2 = Json::parse(json2.str());
  EXPECT_TRUE(all2.at("allocations_per_step").is_null()) << json2.str();
  all2.erase("allocations_per_step");
  EXPECT_EQ(all2.dump().find("null"), std::string::npos) << json2.str();
}

TEST(FeltMass, TheNodesWriterSamplesTheRecordedStatesOnItsOwnEngine) {
  namespace fs = std::filesystem;
  const fs::path dir = test::tempDir("felt_mass_writer");
  auto model = builtin("panda");
  Twin twin(model, TwinParameters{}, TwinPlacement{}, home("panda", *model));
  SessionWriter writer(twin, (dir / "s.csv").string(), (dir / "s.wrench.csv").string(), 1e-3, 64);
  writer.sampleFeltMassWith(makeSimbodyEngine(model, TwinParameters{}));
  writer.start();
  FeltMassRange expected;
  const std::uint64_t steps = 3 * SessionSummary::kFeltMassSampleSteps + 50;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    twin.step(1e-3, force(0, 30.0));
    NodeRecord r;
    r.twin_step = k;
    r.twin_time_s = twin.getTime();
    for (int i = 0; i < model->getNumJoints(); ++i)
      r.q[static_cast<std::size_t>(i)] = twin.getQ()[i];
    while (!writer.getRing().push(r)) std::this_thread::yield();
    if (k % SessionSummary::kFeltMassSampleSteps == 0) expected.add(calcFeltMass(twin.getEngine()));
  }
  ASSERT_EQ(writer.finish(), steps);
  // The same q gives the same H and J on a second engine, whatever qd the twin had.
  const FeltMassRange& got = writer.getFeltMassRange();
  EXPECT_EQ(got.samples, 3u);
  EXPECT_NEAR(got.min_kg, expected.min_kg, 1e-12 * expected.min_kg);
  EXPECT_NEAR(got.max_kg, expected.max_kg, 1e-12 * expected.max_kg);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace haptictwin
