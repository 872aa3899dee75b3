// Simbody engine against the reference engine (the paper's Algorithm 1 on KDL), on every model in
// models/ and every chain of the corpus manifest. Each test prints what it measured as a
// "[ measure ]" line; docs/validation.md tabulates them (tools/validation-report.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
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

// Random joint speeds: up to `speed` rad/s, and a tenth of the range per second for prismatic
// joints, so that 1 s of free motion stays clear of the limits.
Eigen::VectorXd freeMotionVelocity(const RobotModel& m, double speed, std::mt19937& rng) {
  Eigen::VectorXd qd = speed * test::randomUnitBox(m.getNumJoints(), rng);
  for (int i = 0; i < m.getNumJoints(); ++i) {
    const Joint& j = m.getJoint(i);
    if (j.type == JointType::kPrismatic) qd[i] *= 0.1 * (j.upper - j.lower) / speed;
  }
  return qd;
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
  const Eigen::VectorXd qd0 = freeMotionVelocity(*model, 0.2, rng);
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

// A joint reaching its limit while the others move, with 1-4 stops at once, one step of
// dt = 1e-9 s. Both engines resolve the impact by the compression-phase model (eq. 20-22, the
// velocities v+), then add dt times a constrained acceleration. The two differ in which stops
// take part in that acceleration: Simbody's step imposes the stops at the velocity level over
// the step, so only stops still closed after the impact act (the impact leaves the others
// separating); Algorithm 1 keeps the position-level set F of eq. 14-16. So each engine is
// checked against "v+ + dt * qdd" with its own set, to 1e-9 rad/s: Simbody's semi-explicit
// Euler step is exactly that form (only PGS's 1e-13 convergence separates them); RK4 adds the
// dt^2/2 * d(qdd)/dt term the first-order form leaves out (up to ~2e-10 here). The engines then
// agree to within dt times the acceleration difference, which the test bounds by
// dt * (|qdd_closed| + |qdd_F|) + 1e-9. No stop may be left closing, no impact may add energy.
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
    const Eigen::VectorXd a_closed = constrainedAcceleration(*model_engine, q, v_plus, closed);
    const Eigen::VectorXd a_F = constrainedAcceleration(*model_engine, q, v_plus, contacts);
    const Eigen::VectorXd expected_s = v_plus + dt * a_closed;
    const Eigen::VectorXd expected_r = v_plus + dt * a_F;
    const double allowed = dt * (a_closed.cwiseAbs().maxCoeff() + a_F.cwiseAbs().maxCoeff()) + 1e-9;
    setBoth(p, q, qd);
    p.simbody->step(dt, Vector6d::Zero());
    p.reference->step(dt, Vector6d::Zero());
    worst_dv = std::max(worst_dv, (v_plus - qd).cwiseAbs().maxCoeff());
    const double engines = (p.simbody->getQd() - p.reference->getQd()).cwiseAbs().maxCoeff();
    worst_engines = std::max(worst_engines, engines);
    EXPECT_LE(engines, allowed) << "state " << k;
    worst_s = std::max(worst_s, (p.simbody->getQd() - expected_s).cwiseAbs().maxCoeff());
    worst_r = std::max(worst_r, (p.reference->getQd() - expected_r).cwiseAbs().maxCoeff());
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
  const Eigen::VectorXd qd0 = freeMotionVelocity(*model, 0.3, rng);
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
      for (LimitState s : p.reference->getLimitStates()) {
        ASSERT_EQ(s, LimitState::kFree)
            << "limit touched at q " << p.reference->getQ().transpose() << " start "
            << q0.transpose() << " qd0 " << qd0.transpose();
      }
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

// Resting contact. A constant wrench w0 (30 N, 3 N m, random direction) drives the arm from an
// interior configuration for 3 s until it rests against its limits; then a small sinusoidal
// wrench (3 N, 0.3 N m) is added for 2 s so the free joints keep moving while w0 keeps the
// contacts pressed; then -w0 pulls for 1 s. dt = 1 ms. Random wrenches are tried until one
// rests with 3 or more joints at limits at once (and one with at least 1). Checked, in both
// engines: a joint at its limit for two steps in a row moves into it at no more than 1e-9
// (the step after arrival resolves the impact; after that the contact rests or lets go, it
// never creeps or chatters into the stop); both engines end the
// rest phase with the same joints at the same limits; the free joints move under the wiggle;
// the pull takes at least one joint off its limit.
struct RestingResult {
  int at_limits = 0;            // joints at limits at the end of the rest phase (both engines)
  bool same_contacts = false;   // both engines: same joints at the same limits then
  double worst_rest_speed = 0;  // max speed into the limit of a joint there two steps in a row
  double free_speed = 0;        // max |qd| of a free joint during the wiggle
  double worst_diff = 0;        // max |q_simbody - q_reference| over rest and wiggle
  bool released = false;        // some joint left its limit during the pull
};

RestingResult runResting(Pair& p, const Eigen::VectorXd& q0, const Vector6d& w0) {
  RestingResult r;
  const int n = p.model->getNumJoints();
  setBoth(p, q0, Eigen::VectorXd::Zero(n));
  std::vector<LimitState> prev_s = p.simbody->getLimitStates(),
                          prev_r = p.reference->getLimitStates();
  std::vector<LimitState> held;
  const double dt = 1e-3;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    Vector6d w = w0;
    if (t >= 3.0 && t < 5.0) {
      w.head<3>() += 3.0 * Eigen::Vector3d(std::sin(4 * t), std::cos(3 * t), std::sin(5 * t));
      w.tail<3>() += 0.3 * Eigen::Vector3d(std::cos(4 * t), std::sin(3 * t), std::cos(5 * t));
    }
    if (t >= 5.0) w = -w0;
    p.simbody->step(dt, w);
    p.reference->step(dt, w);
    if (t < 5.0) {
      r.worst_diff =
          std::max(r.worst_diff, (p.simbody->getQ() - p.reference->getQ()).cwiseAbs().maxCoeff());
    }
    const Engine* engines[2] = {p.simbody.get(), p.reference.get()};
    std::vector<LimitState>* prevs[2] = {&prev_s, &prev_r};
    for (int e = 0; e < 2; ++e) {
      const std::vector<LimitState>& now = engines[e]->getLimitStates();
      for (int i = 0; i < n; ++i) {
        const size_t si = static_cast<size_t>(i);
        if (now[si] != LimitState::kFree && now[si] == (*prevs[e])[si] && t < 5.0) {
          // Speed into the limit (a joint may leave it slowly; it may not creep into it).
          const double into =
              now[si] == LimitState::kAtUpper ? engines[e]->getQd()[i] : -engines[e]->getQd()[i];
          r.worst_rest_speed = std::max(r.worst_rest_speed, into);
        }
        if (now[si] == LimitState::kFree && t >= 3.0 && t < 5.0) {
          r.free_speed = std::max(r.free_speed, std::abs(engines[e]->getQd()[i]));
        }
      }
      *prevs[e] = now;
    }
    if (k == 2999) {
      held = p.reference->getLimitStates();
      r.same_contacts = held == p.simbody->getLimitStates();
      int at_s = 0, at_r = 0;
      for (size_t i = 0; i < held.size(); ++i) {
        at_r += held[i] != LimitState::kFree;
        at_s += p.simbody->getLimitStates()[i] != LimitState::kFree;
      }
      r.at_limits = std::min(at_s, at_r);
    }
  }
  for (int i = 0; i < n; ++i) {
    const size_t si = static_cast<size_t>(i);
    if (held[si] != LimitState::kFree && p.reference->getLimitStates()[si] == LimitState::kFree) {
      r.released = true;
    }
  }
  return r;
}

// Searches (with the reference engine alone, 3 s at 1 ms) for a start and a constant wrench
// that leaves at least `min_contacts` joints at limits at the end.
bool findRestingScenario(const Pair& p, int min_contacts, std::mt19937& rng, Eigen::VectorXd& q0,
                         Vector6d& w0) {
  std::normal_distribution<double> gauss;
  auto engine = makeReferenceEngine(p.model, TwinParameters{});
  for (int attempt = 0; attempt < 40; ++attempt) {
    q0 = interiorConfiguration(*p.model, rng, 0.3);
    const Eigen::Vector3d f(gauss(rng), gauss(rng), gauss(rng)),
        m(gauss(rng), gauss(rng), gauss(rng));
    w0 << 30.0 * f.normalized(), 3.0 * m.normalized();
    engine->setState(0.0, q0, Eigen::VectorXd::Zero(q0.size()));
    for (int k = 0; k < 3000; ++k) engine->step(1e-3, w0);
    int at = 0;
    for (LimitState s : engine->getLimitStates()) at += s != LimitState::kFree;
    if (at >= min_contacts) return true;
  }
  return false;
}

// Finds a resting scenario with min_contacts or more joints at limits and checks it; false
// when the search found none.
bool checkResting(const std::string& label, Pair& p, int min_contacts, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::VectorXd q0;
  Vector6d w0;
  if (!findRestingScenario(p, min_contacts, rng, q0, w0)) {
    std::cout << "[ measure  ] resting " << label << ": no rest with " << min_contacts
              << "+ joints at limits in 40 random wrenches\n";
    return false;
  }
  const RestingResult r = runResting(p, q0, w0);
  std::cout << "[ measure  ] resting " << label << ": " << r.at_limits
            << " joints at limits; max speed into a limit at rest " << r.worst_rest_speed
            << ", same contacts in both engines " << (r.same_contacts ? "yes" : "no")
            << ", free joints up to " << r.free_speed << " rad/s, max |q_simbody - q_reference| "
            << r.worst_diff << ", released " << r.released << "\n";
  EXPECT_GE(r.at_limits, min_contacts);
  EXPECT_LE(r.worst_rest_speed, 1e-9);
  EXPECT_GT(r.free_speed, 1e-3);
  EXPECT_TRUE(r.released);
  return true;
}

TEST_P(EngineComparison, RestingContactHoldsWithoutOscillation) {
  Pair p = makePair(GetParam());
  EXPECT_TRUE(checkResting(GetParam().label, p, 1, 53)) << "no wrench rests the arm on a limit";
  // Three at once is not reachable by a constant wrench on every chain (the UR arms' +-2 pi
  // ranges, for one); where the search finds it, it is checked the same way.
  checkResting(GetParam().label, p, 3, 59);
}

// Three or more stops at once, required on the Panda (the paper's 7-joint arm) and the SCARA.
TEST(EngineComparisonModels, RestingOnThreeStopsAtOnce) {
  for (const std::string name : {"panda", "scara"}) {
    Pair p = makePair({name, test::modelPath(name), "", "", 1.0});
    EXPECT_TRUE(checkResting(name, p, 3, 59)) << name;
  }
}

// The SCARA through its singularity (q2 = 0, the stretched arm; paper Fig. 6). A simulated hand
// pulls E towards targets with a 300 N/m spring saturated at 30 N: every 2.5 s the target
// alternates between a point beyond the 0.7 m reach, +-0.5 rad off the x axis (the arm
// stretches into q2 = 0), and a point 0.35 m from the base on alternating sides (the arm folds
// out of it). 30 s, each engine with its own hand. Both must stay finite and bounded, and enter
// the stretched pose (|q2| < 0.05 rad) and leave it (|q2| > 0.5 rad) at least 5 times (6 stretch
// phases). They must agree: near the singularity the first-order error of the Simbody step is
// amplified, so agreement is shown as convergence, the largest difference in q falling at
// least 5x from dt = 1 ms to 0.1 ms.
struct ScaraRun {
  int entries[2] = {0, 0}, exits[2] = {0, 0}, sign_changes[2] = {0, 0};
  double worst_diff = 0.0, max_speed = 0.0, min_abs_q2 = 1e300;
};

ScaraRun runScara(double dt) {
  ScaraRun r;
  Pair p = makePair({"scara", test::modelPath("scara"), "", "", 1.0});
  Eigen::VectorXd q0(4);
  q0 << 0.2, 1.2, 0.05, 0.0;
  setBoth(p, q0, Eigen::VectorXd::Zero(4));
  auto hand = [](const Engine& e, const Eigen::Vector3d& target) {
    Eigen::Vector3d f = 300.0 * (target - e.getX_RE().translation());
    f.z() = 0.0;
    if (f.norm() > 30.0) f *= 30.0 / f.norm();
    Vector6d w = Vector6d::Zero();
    w.head<3>() = f;
    return w;
  };
  bool stretched[2] = {false, false};
  const int steps = static_cast<int>(std::lround(30.0 / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const int phase = static_cast<int>(t / 2.5);
    const double side = phase % 4 == 0 ? 0.5 : -0.5;
    const Eigen::Vector3d target =
        phase % 2 == 0 ? Eigen::Vector3d(1.2 * std::cos(side), 1.2 * std::sin(side), 0.2)
                       : Eigen::Vector3d(0.25, (phase % 4 == 1 ? 0.25 : -0.25), 0.2);
    Engine* engines[2] = {p.simbody.get(), p.reference.get()};
    for (int e = 0; e < 2; ++e) {
      const double q2_before = engines[e]->getQ()[1];
      engines[e]->step(dt, hand(*engines[e], target));
      const Eigen::VectorXd& q = engines[e]->getQ();
      EXPECT_TRUE(q.allFinite() && engines[e]->getQd().allFinite()) << "t=" << t;
      r.sign_changes[e] += (q2_before > 0) != (q[1] > 0);
      r.max_speed = std::max(r.max_speed, engines[e]->getQd().cwiseAbs().maxCoeff());
      r.min_abs_q2 = std::min(r.min_abs_q2, std::abs(q[1]));
      if (!stretched[e] && std::abs(q[1]) < 0.05) {
        stretched[e] = true;
        ++r.entries[e];
      } else if (stretched[e] && std::abs(q[1]) > 0.5) {
        stretched[e] = false;
        ++r.exits[e];
      }
    }
    r.worst_diff =
        std::max(r.worst_diff, (p.simbody->getQ() - p.reference->getQ()).cwiseAbs().maxCoeff());
  }
  return r;
}

TEST(EngineComparisonModels, ScaraPassesItsSingularity) {
  const ScaraRun coarse = runScara(1e-3), fine = runScara(1e-4);
  std::cout << "[ measure  ] scara singularity (dt 1 ms): entries " << coarse.entries[0] << " / "
            << coarse.entries[1] << ", exits " << coarse.exits[0] << " / " << coarse.exits[1]
            << ", q2 sign changes " << coarse.sign_changes[0] << " / " << coarse.sign_changes[1]
            << ", min |q2| " << coarse.min_abs_q2 << " rad, max speed " << coarse.max_speed
            << "; max |q_simbody - q_reference| " << coarse.worst_diff << " rad at dt 1 ms, "
            << fine.worst_diff << " at 0.1 ms\n";
  for (const ScaraRun* r : {&coarse, &fine}) {
    for (int e = 0; e < 2; ++e) {
      EXPECT_GE(r->entries[e], 5);
      EXPECT_GE(r->exits[e], 5);
    }
    EXPECT_LT(r->max_speed, 20.0);
  }
  EXPECT_GT(coarse.worst_diff / fine.worst_diff, 5.0);
}

INSTANTIATE_TEST_SUITE_P(EveryChain, EngineComparison, ::testing::ValuesIn(test::allChains()),
                         [](const auto& param_info) { return param_info.param.label; });

}  // namespace
}  // namespace haptictwin
