// The twin and its engines never diverge silently: the time step is checked against the
// explicit step's stability bound, and a step that ends non-finite or implausibly fast is a
// failed step with the state held, on both engines (docs/twin-parameters.md).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <sstream>

#include "fault_engine.hpp"
#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/engine/step_bounds.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {

// gtest prints a failed status by name (found by argument-dependent lookup).
void PrintTo(StepStatus status, std::ostream* out) {
  *out << toString(status);
}

namespace {

std::shared_ptr<const RobotModel> panda() {
  static auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  return model;
}
Eigen::VectorXd pandaHome() {
  return getHomeConfiguration(getBuiltinModel("panda"), *panda());
}
std::unique_ptr<Engine> makeEngine(EngineKind kind, const TwinParameters& p) {
  return kind == EngineKind::kSimbody ? makeSimbodyEngine(panda(), p)
                                      : makeReferenceEngine(panda(), p);
}
Vector6d push() {
  Vector6d w;
  w << 40, 0, -40, 0, 3, 0;
  return w;
}
// The damping matrix D = d_joint I + J^T diag(d_p I3, d_theta I3) J at the engine's state.
Eigen::MatrixXd dampingMatrix(const Engine& e) {
  const TwinParameters& p = e.getParameters();
  const Jacobian J = e.calcJacobian();
  Vector6d d;
  d << p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_theta_Nmsprad,
      p.d_cart_theta_Nmsprad, p.d_cart_theta_Nmsprad;
  const auto n = J.cols();
  return p.d_joint * Eigen::MatrixXd::Identity(n, n) + J.transpose() * d.asDiagonal() * J;
}

std::string expectThrowMessage(const Twin& twin, double dt) {
  try {
    twin.checkTimeStep(dt);
  } catch (const ParameterError& e) {
    return e.what();
  }
  ADD_FAILURE() << "checkTimeStep(" << dt << ") did not throw";
  return "";
}

TEST(StableTimeStep, PaperParametersOnThePandaRefuse50msAndNameTheBound) {
  Twin twin(panda(), TwinParameters{}, TwinPlacement{}, pandaHome());
  const double bound = twin.getStableTimeStep();
  EXPECT_LT(bound, 0.05);
  EXPECT_GE(bound, 2e-3) << "the paper's 2 ms (and our 1 ms) must stay accepted";
  EXPECT_NO_THROW(twin.checkTimeStep(1e-3));
  std::ostringstream bound_text;
  bound_text << bound;
  const std::string msg = expectThrowMessage(twin, 0.05);
  EXPECT_NE(msg.find("dt = 0.05 s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stable time step " + bound_text.str() + " s"), std::string::npos) << msg;
  // Without a namer the library names its fields (the apps name their options).
  EXPECT_NE(msg.find("(I_main_kgm2 0.03 kg m^2, I_other_kgm2 0.006 kg m^2, m_main_kg 30 kg, "
                     "m_other_kg 6 kg), or lower d_joint 0.8"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("use dt "), std::string::npos) << msg;
  // The message names the tighter of the two bounds, and a dt that is no time step at all.
  EXPECT_NE(expectThrowMessage(twin, 1.0).find("stable time step"), std::string::npos);
  EXPECT_NE(expectThrowMessage(twin, std::nan("")).find("must be positive and finite"),
            std::string::npos);
  TwinParameters short_max;
  short_max.max_dt_s = 1e-3;
  const Twin capped(panda(), short_max, TwinPlacement{}, pandaHome());
  EXPECT_NE(expectThrowMessage(capped, 0.05).find("exceeds max_dt_s = 0.001 s"), std::string::npos);

  const Eigen::VectorXd q = twin.getQ();
  const double t = twin.getTime();
  twin.step(0.05, push());
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kBadTimeStep);
  EXPECT_EQ(twin.getNumRefusedSteps(), 1u);
  EXPECT_EQ(twin.getTime(), t);
  EXPECT_EQ((twin.getQ() - q).norm(), 0.0);
  twin.step(bound, push());  // the bound itself is accepted
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kOk);
}

// The minimum over the samples can only be below the bound at the start configuration, and that
// is below each joint's Rayleigh quotient: lambda_max >= D_ii / M_ii, so 2 / lambda_max <=
// 2 M_ii / D_ii (for the Panda's joint 7 about 2 I_main / (d_joint + d_cart_theta) = 26 ms).
TEST(StableTimeStep, IsBelowTheBoundAtTheStartAndEveryJointsRayleighQuotient) {
  for (EngineKind kind : {EngineKind::kSimbody, EngineKind::kReference}) {
    const auto engine = makeEngine(kind, TwinParameters{});  // at the default configuration
    const Eigen::MatrixXd M = engine->calcMassMatrix();
    const Eigen::MatrixXd D = dampingMatrix(*engine);
    const double at_start =
        2.0 /
        Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(D, M).eigenvalues().maxCoeff();
    const double unmargined =
        engine->getStepBounds().stable_dt_s / StepBounds::kStableTimeStepMargin;
    EXPECT_LE(unmargined, at_start * (1 + 1e-12)) << engine->getName();
    for (int i = 0; i < M.rows(); ++i) {
      EXPECT_LE(at_start, 2.0 * M(i, i) / D(i, i) * (1 + 1e-12)) << engine->getName() << " " << i;
    }
  }
}

// The bound is where the explicit step really goes unstable: along the fastest mode at the start,
// a small speed decays at 0.9 times 2 / lambda_max and grows at 1.1 times (per step by
// |1 - dt lambda| = 0.8 and 1.2).
TEST(StableTimeStep, IsWhereTheSimbodyStepGoesUnstable) {
  for (double factor : {0.9, 1.1}) {
    const auto engine = makeEngine(EngineKind::kSimbody, TwinParameters{});
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(dampingMatrix(*engine),
                                                                        engine->calcMassMatrix());
    const Eigen::Index n = eig.eigenvalues().size();
    const Eigen::VectorXd qd0 = 1e-6 * eig.eigenvectors().col(n - 1).normalized();
    engine->setState(0.0, engine->getQ(), qd0);
    const double dt = factor * 2.0 / eig.eigenvalues()[n - 1];
    for (int k = 0; k < 40; ++k) engine->step(dt, Vector6d::Zero());
    const double growth = engine->getQd().norm() / qd0.norm();
    if (factor < 1.0) {
      EXPECT_LT(growth, std::pow(0.8, 40) * 10) << "dt " << dt;
    } else {
      EXPECT_GT(growth, std::pow(1.2, 40) / 10) << "dt " << dt;
    }
  }
}

TEST(StableTimeStep, TinyOtherInertiaAt1kHzIsRefusedByTheTwin) {
  TwinParameters p;
  p.I_other_kgm2 = 1e-5;
  Twin twin(panda(), p, TwinPlacement{}, pandaHome());
  EXPECT_LT(twin.getStableTimeStep(), 1e-3);
  const std::string msg = expectThrowMessage(twin, 1e-3);
  EXPECT_NE(msg.find("I_other_kgm2 1e-05 kg m^2"), std::string::npos) << msg;
  // The dt to type is below the bound, 3 digits: accepted as typed.
  EXPECT_NE(msg.find("use dt 1.24e-05 s or less (a rate of 8.01e+04 Hz or more)"),
            std::string::npos)
      << msg;
  EXPECT_NO_THROW(twin.checkTimeStep(1.24e-05));
  for (int k = 0; k < 100; ++k) {
    twin.step(1e-3, push());
    ASSERT_EQ(twin.getLastStepStatus(), StepStatus::kBadTimeStep);
  }
  EXPECT_EQ(twin.getQd().norm(), 0.0);
  EXPECT_TRUE(twin.getX_HF_setpoint().matrix().allFinite());
}

// Stepped directly (past the twin's time-step check), I_other = 1e-5 at 1 kHz is 80 times beyond
// the stability bound: the light wrist modes ring up until the joint speeds run away (without the
// guard past 1e200 rad/s). Every step that would leave the plausible range fails, and then the
// state is exactly the one from before it.
class DivergingEngine : public ::testing::TestWithParam<EngineKind> {};

TEST_P(DivergingEngine, FailsTheStepAndHoldsTheStateNeverReaching1e200) {
  TwinParameters p;
  p.I_other_kgm2 = 1e-5;
  const auto engine = makeEngine(GetParam(), p);
  engine->setState(0.0, pandaHome(), Eigen::VectorXd::Zero(7));
  const double max_speed = engine->getStepBounds().max_speed;
  ASSERT_TRUE(std::isfinite(max_speed));
  Eigen::VectorXd q = engine->getQ(), qd = engine->getQd();
  for (int k = 0; k < 2000; ++k) {
    const std::uint64_t failed = engine->getNumFailedSteps();
    const double t = engine->getTime();
    const Eigen::Isometry3d X = engine->getX_RE();
    engine->step(1e-3, push());
    ASSERT_TRUE(engine->getQ().allFinite() && engine->getQd().allFinite()) << "step " << k;
    ASSERT_LE(engine->getQd().norm(), max_speed) << "step " << k;
    ASSERT_LE(engine->getNumFailedSteps(), failed + 1) << "step " << k;
    if (engine->getNumFailedSteps() == failed + 1) {
      ASSERT_EQ(engine->getTime(), t);
      ASSERT_EQ((engine->getQ() - q).norm(), 0.0);
      ASSERT_EQ((engine->getQd() - qd).norm(), 0.0);
      ASSERT_TRUE(engine->getX_RE().isApprox(X, 0.0));
    }
    q = engine->getQ();
    qd = engine->getQd();
  }
  std::cout << "[ guard    ] " << engine->getName() << ": " << engine->getNumFailedSteps()
            << " of 2000 steps failed; max_speed " << max_speed << "\n";
  EXPECT_GT(engine->getNumFailedSteps(), 0u);
}

INSTANTIATE_TEST_SUITE_P(BothEngines, DivergingEngine,
                         ::testing::Values(EngineKind::kSimbody, EngineKind::kReference),
                         [](const ::testing::TestParamInfo<EngineKind>& p) {
                           return std::string(toString(p.param));
                         });

// A failing step (test::FaultEngine's absurd wrench) reached through the twin, once in free
// motion and once with a stop engaged (the complementarity problems then take part):
// kEngineFailed, state and setpoint held, counted once per step, reported by the session summary;
// the next good step goes on.
class FailedTwinStep : public ::testing::TestWithParam<EngineKind> {};

int countEngaged(const Twin& twin) {
  int engaged = 0;
  for (LimitState s : twin.getLimitStates()) engaged += s != LimitState::kFree;
  return engaged;
}

void expectFailedAndHeld(Twin& twin, test::FaultEngine& faults, std::uint64_t failed_after) {
  const Eigen::VectorXd q = twin.getQ(), qd = twin.getQd();
  const Eigen::Isometry3d X_HF = twin.getX_HF_setpoint();
  const double t = twin.getTime();
  faults.failNextSteps(1);
  twin.step(1e-3, push());
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kEngineFailed);
  // Once, although the reference engine's failed step solved up to five complementarity
  // problems.
  EXPECT_EQ(twin.getNumFailedSteps(), failed_after);
  EXPECT_EQ(twin.getTime(), t);
  EXPECT_EQ((twin.getQ() - q).norm(), 0.0);
  EXPECT_EQ((twin.getQd() - qd).norm(), 0.0);
  EXPECT_TRUE(twin.getX_HF_setpoint().isApprox(X_HF, 0.0));
  twin.step(1e-3, push());
  EXPECT_EQ(twin.getLastStepStatus(), StepStatus::kOk);
  EXPECT_GT(twin.getTime(), t);
  EXPECT_EQ(twin.getNumFailedSteps(), failed_after);
}

TEST_P(FailedTwinStep, IsReportedHeldAndCounted) {
  auto fault = std::make_unique<test::FaultEngine>(makeEngine(GetParam(), TwinParameters{}));
  test::FaultEngine& faults = *fault;
  Twin twin(panda(), std::move(fault), TwinPlacement{}, pandaHome());
  SessionSummary summary(twin);
  for (int k = 0; k < 100; ++k) twin.step(1e-3, push());
  ASSERT_EQ(countEngaged(twin), 0) << "the first failure must come in free motion";
  expectFailedAndHeld(twin, faults, 1);
  EXPECT_STREQ(toString(StepStatus::kEngineFailed), "engine step failed, state held");

  for (int k = 0; k < 3000; ++k) twin.step(1e-3, push());  // into the limits
  ASSERT_GE(countEngaged(twin), 1) << "the second failure must come while a stop is engaged";
  expectFailedAndHeld(twin, faults, 2);

  summary.add(twin);
  EXPECT_EQ(summary.getNumFailedEngineSteps(), 2u);
  std::ostringstream json, text;
  summary.printJson(json);
  EXPECT_EQ(Json::parse(json.str()).at("engine_failures"), 2) << json.str();
  summary.printText(text);
  EXPECT_NE(text.str().find("engine failures 2 (FAILED"), std::string::npos) << text.str();
}

INSTANTIATE_TEST_SUITE_P(BothEngines, FailedTwinStep,
                         ::testing::Values(EngineKind::kSimbody, EngineKind::kReference),
                         [](const ::testing::TestParamInfo<EngineKind>& p) {
                           return std::string(toString(p.param));
                         });

// With the paper's parameters every built-in model runs at the paper's 2 ms (and our 1 ms), and
// both engines, from their own M and J, find the same bounds (M and J agree to about 1e-12,
// docs/validation.md; the relative tolerance leaves three orders of magnitude for the
// eigenvalue solves).
TEST(StepBounds, EveryBuiltinModelRunsAt2msAndBothEnginesAgree) {
  for (const std::string& name : listBuiltinModels()) {
    auto model = std::make_shared<const RobotModel>(loadBuiltinModel(name));
    const auto simbody = makeSimbodyEngine(model, TwinParameters{});
    const auto reference = makeReferenceEngine(model, TwinParameters{});
    const StepBounds& a = simbody->getStepBounds();
    const StepBounds& b = reference->getStepBounds();
    std::cout << "[ measure  ] " << name << ": stable time step " << a.stable_dt_s * 1e3
              << " ms (fastest mode at " << model->getJoint(a.limiting_joint).name << ", "
              << a.limiting_damping << "), |J^T w| <= " << a.max_joint_torque << ", speed bound "
              << a.max_speed << "\n";
    EXPECT_GE(a.stable_dt_s, 2e-3) << name;
    EXPECT_NEAR(a.stable_dt_s, b.stable_dt_s, 1e-9 * b.stable_dt_s) << name;
    EXPECT_NEAR(a.max_speed, b.max_speed, 1e-9 * b.max_speed) << name;
    EXPECT_EQ(a.limiting_joint, b.limiting_joint) << name;
  }
}

// A model whose lengths overflow the dynamics (scale 1e300: NaN poses from the first step, once
// with step_status 0) never becomes a twin, on either engine. The loader may refuse it first;
// either way it is a ModelError.
// calcStepBounds' own check (the magnitude bounds at load refuse a panda at scale 1e300 before
// any engine exists): an engine whose M or J is not finite, or whose M is not positive definite,
// at a sampled configuration gives no bounds but a ModelError naming the model and the sample.
TEST(StepBounds, ANonFiniteOrIndefiniteMassMatrixOrJacobianIsRefused) {
  const auto model = panda();
  const int n = model->getNumJoints();
  const double nan = std::nan("");
  struct Case {
    const char* what;
    std::function<void(Eigen::MatrixXd&, Jacobian&)> spoil;
  };
  const Case cases[] = {
      {"NaN in M", [&](Eigen::MatrixXd& M, Jacobian&) { M(1, 1) = nan; }},
      {"inf in J", [&](Eigen::MatrixXd&, Jacobian& J) { J(0, 2) = INFINITY; }},
      {"M not positive definite", [&](Eigen::MatrixXd& M, Jacobian&) { M(0, 0) = -1.0; }},
  };
  for (const Case& c : cases) {
    int calls = 0;
    const MassAndJacobianAt at = [&](const Eigen::VectorXd&, Eigen::MatrixXd& M, Jacobian& J) {
      M = Eigen::MatrixXd::Identity(n, n);  // valid but for the spoilt entry, from sample 3 on
      J = Jacobian::Identity(6, n);
      if (++calls > 3) c.spoil(M, J);
    };
    try {
      calcStepBounds(*model, TwinParameters{}, at);
      ADD_FAILURE() << c.what << " was accepted";
    } catch (const ModelError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(model->getSource() + ": the mass matrix", 0), 0u)
          << c.what << ": " << msg;
      EXPECT_NE(msg.find("(sample 3)"), std::string::npos) << c.what << ": " << msg;
    }
  }
}

// The node's freezes stop the twin in place: qd = 0, q, time and setpoint unchanged, nothing
// allocated, and the next steps allocate nothing either.
TEST(StopMotion, HoldsQAndAllocatesNothingOnBothEngines) {
  for (EngineKind kind : {EngineKind::kSimbody, EngineKind::kReference}) {
    Twin twin(panda(), TwinParameters{}, TwinPlacement{}, pandaHome(), OutOfLimits::kReject, kind);
    for (int k = 0; k < 200; ++k) twin.step(1e-3, push());
    const Eigen::VectorXd q = twin.getQ();
    const Eigen::Isometry3d X_HF = twin.getX_HF_setpoint();
    const double t = twin.getTime();
    const std::uint64_t before = getAllocationCount();
    twin.stopMotion();
    EXPECT_EQ(getAllocationCount() - before, 0u) << toString(kind);
    EXPECT_EQ(twin.getQd().norm(), 0.0);
    EXPECT_EQ((twin.getQ() - q).norm(), 0.0);
    EXPECT_EQ(twin.getTime(), t);
    EXPECT_TRUE(twin.getX_HF_setpoint().isApprox(X_HF, 0.0));
    for (int k = 0; k < 100; ++k) {
      twin.step(1e-3, push());
      if (k % 10 == 0) twin.stopMotion();
    }
    EXPECT_EQ(getAllocationCount() - before, 0u) << toString(kind);
    EXPECT_GT((twin.getQ() - q).norm(), 0.0) << "it moves on after a stop";
  }
}

TEST(StepBounds, StartSpeedBeyondTheBoundIsRefused) {
  const auto engine = makeEngine(EngineKind::kReference, TwinParameters{});
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(engine->getQ().size());
  qd[0] = 2.0 * engine->getStepBounds().max_speed;
  EXPECT_THROW(engine->setState(0.0, engine->getQ(), qd), ConfigurationError);
}

}  // namespace
}  // namespace haptictwin
