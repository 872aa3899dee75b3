// Simbody engine against the reference engine (the paper's Algorithm 1 on KDL), on every model in
// models/ and every chain of the corpus manifest. Each test prints what it measured as a
// "[ measure ]" line; docs/validation.md tabulates them (tools/validation-report.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "haptictwin/engine/engine.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

using test::ChainCase;

struct Pair {
  std::shared_ptr<const RobotModel> model;
  std::unique_ptr<Engine> simbody, reference;
};

Pair makePair(const ChainCase& c, const TwinParameters& params = TwinParameters{}) {
  Pair p;
  p.model = std::make_shared<const RobotModel>(test::loadChain(c));
  p.simbody = makeSimbodyEngine(p.model, params);
  p.reference = makeReferenceEngine(p.model, params);
  return p;
}

void setBoth(Pair& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  p.simbody->setState(0.0, q, qd);
  p.reference->setState(0.0, q, qd);
}

// A configuration at least `margin` (rad or m) inside every limit.
Eigen::VectorXd interiorConfiguration(const RobotModel& m, std::mt19937& rng, double margin) {
  Eigen::VectorXd q = test::randomConfiguration(m, rng);
  for (int i = 0; i < m.getNumJoints(); ++i) {
    const Joint& j = m.getJoint(i);
    if (!j.hasPositionLimits()) continue;
    const double half = 0.5 * (j.upper - j.lower);
    const double mid = 0.5 * (j.upper + j.lower);
    const double room = std::max(0.0, half - margin);
    q[i] = std::min(std::max(q[i], mid - room), mid + room);
  }
  return q;
}

double relDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, std::max(a.norm(), b.norm()));
}

class EngineComparison : public ::testing::TestWithParam<ChainCase> {};

// H(q), c(q, qd), J(q) and X_RE(q) at 20 random states agree to 1e-9 relative to their norm:
// both are exact recursive algorithms on the same chain and inertia, so only rounding differs.
TEST_P(EngineComparison, DynamicsQuantitiesAgreeAtRandomStates) {
  Pair p = makePair(GetParam());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  double worst_H = 0, worst_c = 0, worst_J = 0, worst_X = 0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = test::randomConfiguration(*p.model, rng);
    Eigen::VectorXd qd(q.size());
    for (int i = 0; i < qd.size(); ++i) qd[i] = speed(rng);
    setBoth(p, q, qd);
    worst_H =
        std::max(worst_H, relDiff(p.simbody->calcMassMatrix(), p.reference->calcMassMatrix()));
    worst_c =
        std::max(worst_c, relDiff(p.simbody->calcBiasTorques(), p.reference->calcBiasTorques()));
    worst_J = std::max(worst_J, relDiff(p.simbody->calcJacobian(), p.reference->calcJacobian()));
    worst_X =
        std::max(worst_X, relDiff(p.simbody->getX_RE().matrix(), p.reference->getX_RE().matrix()));
  }
  std::cout << "[ measure  ] quantities " << GetParam().label << ": H " << worst_H << ", c "
            << worst_c << ", J " << worst_J << ", X_RE " << worst_X << "\n";
  EXPECT_LT(worst_H, 1e-9);
  EXPECT_LT(worst_c, 1e-9);
  EXPECT_LT(worst_J, 1e-9);
  EXPECT_LT(worst_X, 1e-9);
}

// Free motion (no limit touched) under the same time-varying wrench for 1 s: the difference
// falls about 10x per 10x smaller step, since Simbody's semi-explicit Euler is first order and
// RK4 is fourth order. Accepted ratio per decade: 5 to 20.
TEST_P(EngineComparison, FreeMotionConvergesAtFirstOrder) {
  const ChainCase& c = GetParam();
  std::mt19937 rng(23);
  const auto model = std::make_shared<const RobotModel>(test::loadChain(c));
  const Eigen::VectorXd q0 = interiorConfiguration(*model, rng, 0.6);
  const Eigen::VectorXd qd0 = 0.2 * Eigen::VectorXd::Random(q0.size());
  auto wrench = [](double t) {
    Vector6d w;
    w << 6 * std::sin(3 * t), 5 * std::cos(2 * t), 4 * std::sin(5 * t + 1), 0.4 * std::cos(4 * t),
        0.3 * std::sin(6 * t), 0.5 * std::cos(3 * t + 2);
    return w;
  };
  std::vector<double> errors;
  for (double dt : {1e-3, 1e-4, 1e-5}) {
    Pair p = makePair(c);
    setBoth(p, q0, qd0);
    double err = 0.0;
    const int steps = static_cast<int>(std::lround(1.0 / dt));
    for (int k = 0; k < steps; ++k) {
      const Vector6d w = wrench(k * dt);
      p.simbody->step(dt, w);
      p.reference->step(dt, w);
      for (LimitState s : p.reference->getLimitStates()) {
        ASSERT_EQ(s, LimitState::kFree) << "a limit was touched; choose a gentler scenario";
      }
      err = std::max(err, (p.simbody->getQ() - p.reference->getQ()).cwiseAbs().maxCoeff());
    }
    errors.push_back(err);
  }
  std::cout << "[ measure  ] free motion " << c.label
            << ": max |q_simbody - q_reference| = " << errors[0] << " (dt 1e-3), " << errors[1]
            << " (1e-4), " << errors[2] << " (1e-5)\n";
  EXPECT_GT(errors[0] / errors[1], 5.0);
  EXPECT_LT(errors[0] / errors[1], 20.0);
  EXPECT_GT(errors[1] / errors[2], 5.0);
  EXPECT_LT(errors[1] / errors[2], 20.0);
}

// LCP(A, b) solved by trying every subset of active contacts with Eigen's dense LDLT; unique for
// a positive definite A. Written here, independent of both engines' solvers.
Eigen::VectorXd bruteForceLcp(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const int m = static_cast<int>(b.size());
  const double tol = 1e-10 * (1 + b.cwiseAbs().maxCoeff());
  for (unsigned mask = 0; mask < (1u << m); ++mask) {
    std::vector<int> S;
    for (int i = 0; i < m; ++i) {
      if (mask & (1u << i)) S.push_back(i);
    }
    Eigen::MatrixXd A_SS(S.size(), S.size());
    Eigen::VectorXd b_S(S.size());
    for (size_t r = 0; r < S.size(); ++r) {
      b_S[r] = b[S[r]];
      for (size_t c = 0; c < S.size(); ++c) A_SS(r, c) = A(S[r], S[c]);
    }
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m);
    if (!S.empty()) {
      const Eigen::VectorXd x_S = A_SS.ldlt().solve(-b_S);
      for (size_t r = 0; r < S.size(); ++r) x[S[r]] = x_S[r];
    }
    const Eigen::VectorXd w = A * x + b;
    if (x.minCoeff() >= -tol && w.minCoeff() >= -tol) return x;
  }
  ADD_FAILURE() << "no LCP solution";
  return Eigen::VectorXd::Zero(m);
}

using Contacts = std::vector<std::pair<int, double>>;  // joint, sign (+1 lower, -1 upper)

Eigen::MatrixXd directionMatrix(int n, const Contacts& contacts) {  // F of eq. 16
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, static_cast<int>(contacts.size()));
  for (size_t k = 0; k < contacts.size(); ++k)
    F(contacts[k].first, static_cast<int>(k)) = contacts[k].second;
  return F;
}

// Compression-phase impact, eq. 20-22: qd + H^-1 F gamma.
Eigen::VectorXd impactModel(const Eigen::MatrixXd& H, const Eigen::VectorXd& qd,
                            const Contacts& contacts) {
  const Eigen::MatrixXd F = directionMatrix(static_cast<int>(qd.size()), contacts);
  const Eigen::MatrixXd HinvF = H.ldlt().solve(F);
  return qd + HinvF * bruteForceLcp(F.transpose() * HinvF, F.transpose() * qd);
}

// Constrained acceleration, eq. 12-19, with no wrench, for the contacts closed and at rest.
// H, c and J come from `e` set to (q, qd) (KDL, cross-checked against Simbody above).
Eigen::VectorXd constrainedAcceleration(Engine& e, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& qd, const Contacts& closed) {
  e.setState(0.0, q, qd);
  const TwinParameters& p = e.getParameters();
  const Eigen::MatrixXd H = e.calcMassMatrix();
  const Jacobian J = e.calcJacobian();
  Vector6d d;
  d << p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_p_Nspm, p.d_cart_theta_Nmsprad,
      p.d_cart_theta_Nmsprad, p.d_cart_theta_Nmsprad;
  const Eigen::VectorXd tau_hat =
      -p.d_joint * qd - J.transpose() * d.asDiagonal() * J * qd - e.calcBiasTorques();
  const Eigen::MatrixXd F = directionMatrix(static_cast<int>(q.size()), closed);
  const Eigen::MatrixXd HinvF = H.ldlt().solve(F);
  const Eigen::VectorXd u = H.ldlt().solve(tau_hat);
  return u + HinvF * bruteForceLcp(F.transpose() * HinvF, F.transpose() * u);
}

// A joint reaching its limit while the others move, with 1-4 stops at once. One step of
// dt = 1e-9 s holds the impact plus dt times the constrained acceleration of the stops still
// closed after it. Both engines must match that model (impact by eq. 20-22, then eq. 12-19) to
// 1e-9 rad/s. Simbody's semi-explicit Euler step is exactly "impact + dt * qdd", so only PGS's
// convergence (1e-13) separates it from the model. RK4 also carries the dt^2/2 * d(qdd)/dt term
// the first-order model leaves out: up to ~2e-10 here (at dt = 1e-7 it was 1.8e-6 on the
// full-size excavator, whose light links spin up to ~100 rad/s after an impact). No stop may be
// left closing, and no impact may add kinetic energy.
TEST_P(EngineComparison, ImpactsMatchTheCompressionPhaseModel) {
  Pair p = makePair(GetParam());
  auto model_engine = makeReferenceEngine(p.model, TwinParameters{});
  const int n = p.model->getNumJoints();
  std::vector<int> limited;
  for (int i = 0; i < n; ++i) {
    if (p.model->getJoint(i).hasPositionLimits()) limited.push_back(i);
  }
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double dt = 1e-9;
  double worst_engines = 0, worst_s = 0, worst_r = 0, worst_closing = 0, worst_dv = 0;
  double worst_energy_gain = -1e300;
  int multi = 0;
  for (int k = 0; k < 40; ++k) {
    Eigen::VectorXd q = test::randomConfiguration(*p.model, rng);
    Eigen::VectorXd qd(n);
    for (int i = 0; i < n; ++i) qd[i] = 2.0 * u(rng) - 1.0;
    std::shuffle(limited.begin(), limited.end(), rng);
    const int m = std::min<int>(1 + k % 4, static_cast<int>(limited.size()));
    multi += m >= 2;
    Contacts contacts;
    for (int c = 0; c < m; ++c) {
      const int i = limited[static_cast<size_t>(c)];
      const bool upper = u(rng) < 0.5;
      q[i] = upper ? p.model->getJoint(i).upper : p.model->getJoint(i).lower;
      qd[i] = (upper ? 1.0 : -1.0) * (0.2 + 1.5 * u(rng));  // into the stop
      contacts.emplace_back(i, upper ? -1.0 : 1.0);
    }
    model_engine->setState(0.0, q, qd);
    const Eigen::MatrixXd H = model_engine->calcMassMatrix();
    const double ke0 = 0.5 * qd.dot(H * qd);
    const Eigen::VectorXd v_plus = impactModel(H, qd, contacts);
    Contacts closed;
    for (const auto& [i, s] : contacts) {
      if (s * v_plus[i] <= 1e-9) closed.emplace_back(i, s);
    }
    const Eigen::VectorXd expected =
        v_plus + dt * constrainedAcceleration(*model_engine, q, v_plus, closed);
    setBoth(p, q, qd);
    p.simbody->step(dt, Vector6d::Zero());
    p.reference->step(dt, Vector6d::Zero());
    worst_dv = std::max(worst_dv, (expected - qd).cwiseAbs().maxCoeff());
    worst_engines =
        std::max(worst_engines, (p.simbody->getQd() - p.reference->getQd()).cwiseAbs().maxCoeff());
    worst_s = std::max(worst_s, (p.simbody->getQd() - expected).cwiseAbs().maxCoeff());
    worst_r = std::max(worst_r, (p.reference->getQd() - expected).cwiseAbs().maxCoeff());
    for (const auto& [i, s] : contacts) {
      worst_closing =
          std::max({worst_closing, -s * p.simbody->getQd()[i], -s * p.reference->getQd()[i]});
    }
    for (const Engine* e : {p.simbody.get(), p.reference.get()}) {
      worst_energy_gain = std::max(worst_energy_gain, e->calcKineticEnergy() - ke0);
    }
  }
  std::cout << "[ measure  ] impact " << GetParam().label << " (" << multi
            << " of 40 with 2-4 stops, velocity changes up to " << worst_dv
            << " rad/s): |qd_simbody - qd_reference| " << worst_engines << ", vs model: simbody "
            << worst_s << ", reference " << worst_r << "; still closing " << worst_closing
            << " rad/s; max KE change " << worst_energy_gain << " J\n";
  EXPECT_GT(worst_dv, 0.1);  // the impacts did change the velocities
  EXPECT_LT(worst_s, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  EXPECT_LT(worst_engines, 1e-9);
  EXPECT_LT(worst_closing, 1e-9);
  EXPECT_LT(worst_energy_gain, 1e-9) << "an impact increased the kinetic energy";
}

// Friction off, no input, free motion for 1 s: RK4 conserves the kinetic energy to ~dt^4; the
// semi-explicit Euler step to ~dt (its deviation falls 5-20x per decade of dt).
TEST_P(EngineComparison, EnergyIsConservedToTheStepperOrderWithoutFriction) {
  const ChainCase& c = GetParam();
  TwinParameters frictionless;
  frictionless.d_joint = frictionless.d_cart_p_Nspm = frictionless.d_cart_theta_Nmsprad = 0.0;
  std::mt19937 rng(41);
  const auto model = std::make_shared<const RobotModel>(test::loadChain(c));
  const Eigen::VectorXd q0 = interiorConfiguration(*model, rng, 0.6);
  const Eigen::VectorXd qd0 = 0.3 * Eigen::VectorXd::Random(q0.size());
  double drift_simbody[2], drift_reference[2];
  int idx = 0;
  for (double dt : {1e-3, 1e-4}) {
    Pair p = makePair(c, frictionless);
    setBoth(p, q0, qd0);
    const double ke0 = p.reference->calcKineticEnergy();
    double ds = 0, dr = 0;
    for (int k = 0; k < static_cast<int>(std::lround(1.0 / dt)); ++k) {
      p.simbody->step(dt, Vector6d::Zero());
      p.reference->step(dt, Vector6d::Zero());
      for (LimitState s : p.reference->getLimitStates()) ASSERT_EQ(s, LimitState::kFree);
      ds = std::max(ds, std::abs(p.simbody->calcKineticEnergy() - ke0) / ke0);
      dr = std::max(dr, std::abs(p.reference->calcKineticEnergy() - ke0) / ke0);
    }
    drift_simbody[idx] = ds;
    drift_reference[idx] = dr;
    ++idx;
  }
  std::cout << "[ measure  ] energy " << c.label << ": max relative KE change simbody "
            << drift_simbody[0] << " (dt 1e-3), " << drift_simbody[1] << " (1e-4); reference "
            << drift_reference[0] << ", " << drift_reference[1] << "\n";
  EXPECT_LT(drift_reference[0], 1e-8);
  EXPECT_GT(drift_simbody[0] / drift_simbody[1], 5.0);
  EXPECT_LT(drift_simbody[0] / drift_simbody[1], 20.0);
  EXPECT_LT(drift_simbody[1], 1e-2);
}

INSTANTIATE_TEST_SUITE_P(EveryChain, EngineComparison, ::testing::ValuesIn(test::allChains()),
                         [](const auto& param_info) { return param_info.param.label; });

}  // namespace
}  // namespace haptictwin
