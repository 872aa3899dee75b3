// The reference engine: the paper's Algorithm 1 written directly on KDL, as an independent check
// of the Simbody engine. H from ChainDynParam (CRBA), c from ChainDynParam (RNE), J from
// ChainJntToJacSolver, forward kinematics from ChainFkSolverPos_recursive; joint limits as an
// impact (eq. 20-22) followed by constraint torques (eq. 12-19), both solved exactly by
// LcpSolver; RK4 integration; clamping. See docs/validation.md.
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "clamp_to_limits.hpp"
#include "engine_base.hpp"
#include "kdl_chain.hpp"
#include "limit_state.hpp"

#include "haptictwin/engine/lcp_solver.hpp"
#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/artificial_inertia.hpp"

namespace haptictwin {
namespace {

class ReferenceEngine final : public detail::EngineBase {
 public:
  ReferenceEngine(std::shared_ptr<const RobotModel> model, const TwinParameters& params)
      : EngineBase(std::move(model), params),
        chain_(buildKdlChain(*model_, calcArtificialInertia(*model_, params_))),
        dyn_(chain_, KDL::Vector::Zero()),
        jac_solver_(chain_),
        fk_solver_(chain_),
        kq_(static_cast<unsigned>(n_)),
        kqd_(static_cast<unsigned>(n_)),
        kc_(static_cast<unsigned>(n_)),
        kH_(static_cast<unsigned>(n_)),
        kJ_(static_cast<unsigned>(n_)),
        llt_(n_),
        lcp_(countLimited()) {
    H_.setZero(n_, n_);
    J_.setZero(6, n_);
    c_.setZero(n_);
    for (Eigen::VectorXd* v : {&tau_hat_, &qdd_free_, &qdd_, &q_stage_, &qd_stage_, &k_qd_sum_,
                               &k_qdd_sum_, &q0_, &qd0_}) {
      v->setZero(n_);
    }
    HinvF_.setZero(n_, n_);
    A_.setZero(n_, n_);
    b_.setZero(n_);
    x_.setZero(n_);
    contact_joint_.assign(static_cast<size_t>(n_), 0);
    contact_sign_.assign(static_cast<size_t>(n_), 0.0);
    damping_ << params_.d_cart_p_Nspm, params_.d_cart_p_Nspm, params_.d_cart_p_Nspm,
        params_.d_cart_theta_Nmsprad, params_.d_cart_theta_Nmsprad, params_.d_cart_theta_Nmsprad;
    setState(0.0, model_->getDefaultConfiguration(), Eigen::VectorXd::Zero(n_));
    bounds_ = calcStepBounds(*model_, params_,
                             [this](const Eigen::VectorXd& q, Eigen::MatrixXd& M, Jacobian& J) {
                               calcMassMatrixAt(q);
                               M = H_;
                               calcJacobianAt(q);
                               J = J_;
                             });
    guard_ = detail::StepGuard(n_, bounds_.max_speed);
  }

  const char* getName() const override { return "reference"; }

  void setState(double time_s, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override {
    model_->checkConfiguration(q);
    model_->checkVelocity(qd);
    guard_.checkStartSpeed(qd);
    q_ = q;
    qd_ = qd;
    clock_.reset(time_s);
    updateContacts();
    updatePose();
  }

  void stopMotion() noexcept override { qd_.setZero(); }  // q, contacts and pose unchanged

  Eigen::MatrixXd calcMassMatrix() const override {
    calcMassMatrixAt(q_);
    return H_;
  }
  Eigen::VectorXd calcBiasTorques() const override {
    calcCoriolisAt(q_, qd_);
    return c_;
  }
  Jacobian calcJacobian() const override {
    calcJacobianAt(q_);
    return J_;
  }
  double calcKineticEnergy() const override {
    const Eigen::MatrixXd H = calcMassMatrix();
    return 0.5 * qd_.dot(H * qd_);
  }

 private:
  // Algorithm 1 of the paper, one step.
  void takeStep(double dt, const Vector6d& wrench_E_R) noexcept override {
    HAPTICTWIN_INVARIANT(q_stage_.size() == n_ && qd_stage_.size() == n_ && HinvF_.rows() == n_ &&
                             HinvF_.cols() == n_ && A_.rows() == n_ && b_.size() == n_ &&
                             contact_joint_.size() == static_cast<std::size_t>(n_),
                         "reference engine: a workspace is not sized for the model");
    guard_.save(clock_, q_, qd_, X_RE_);
    lcp_failed_ = false;
    // Lines 2-4: impact with the contacts found after the previous step (eq. 20-22).
    if (m_ > 0) {
      calcMassMatrixAt(q_);
      llt_.compute(H_);
      calcHinvF();
      for (int i = 0; i < m_; ++i) b_[i] = sign(i) * qd_[joint(i)];
      if (!lcp_.solve(A_.topLeftCorner(m_, m_), b_.head(m_), x_.head(m_))) lcp_failed_ = true;
      qd_.noalias() += HinvF_.leftCols(m_) * x_.head(m_);
    }
    // Lines 5-12: constrained dynamics (eq. 12-19), integrated with RK4. The contact set F is
    // the one of this step; each stage solves its own complementarity problem.
    q0_ = q_;
    qd0_ = qd_;
    const double h = dt;
    // k1 at q0 = q: when the impact ran, H(q) and its factor are already there.
    calcAcceleration(q0_, qd0_, wrench_E_R, /*mass_matrix_ready=*/m_ > 0);
    k_qd_sum_ = qd0_;
    k_qdd_sum_ = qdd_;
    for (int stage = 1; stage <= 3; ++stage) {
      const double a = stage == 3 ? h : 0.5 * h;
      // Stage state from the previous stage's derivatives (qd_stage_, qdd_).
      const Eigen::VectorXd& qd_prev = stage == 1 ? qd0_ : qd_stage_;
      q_stage_ = q0_ + a * qd_prev;
      qd_stage_ = qd0_ + a * qdd_;
      calcAcceleration(q_stage_, qd_stage_, wrench_E_R, false);
      const double weight = stage == 3 ? 1.0 : 2.0;
      k_qd_sum_ += weight * qd_stage_;
      k_qdd_sum_ += weight * qdd_;
    }
    q_ = q0_ + (h / 6.0) * k_qd_sum_;
    qd_ = qd0_ + (h / 6.0) * k_qdd_sum_;
    // Lines 13-14: clamp to the limits, then the contact set for the next step (eq. 14, 16).
    for (int i = 0; i < n_; ++i) q_[i] = detail::clampToLimits(q_[i], model_->getJoint(i));
    clock_.advance(dt);
    updateContacts();
    updatePose();
    // A failed complementarity solve (any of the up to five) or a diverged state fails the
    // whole step, once.
    if (lcp_failed_ || !guard_.accepts(q_, qd_, X_RE_)) {
      guard_.restore(clock_, q_, qd_, X_RE_);
      updateContacts();
    }
  }

  int countLimited() const {
    int m = 0;
    for (const Joint& j : model_->getJoints()) m += j.hasPositionLimits() ? 1 : 0;
    if (m > LcpSolver::kMaxSize) {
      throw ParameterError(shownPath(model_->getSource()) +
                           ": the reference engine solves joint limits "
                           "exactly for up to " +
                           std::to_string(LcpSolver::kMaxSize) +
                           " limited joints; this chain has " + std::to_string(m));
    }
    return m;
  }

  int joint(int contact) const { return contact_joint_[static_cast<size_t>(contact)]; }
  double sign(int contact) const { return contact_sign_[static_cast<size_t>(contact)]; }

  void calcMassMatrixAt(const Eigen::VectorXd& q) const {
    toKdlJoints(q, kq_);
    dyn_.JntToMass(kq_, kH_);
    H_ = kH_.data;
  }
  void calcCoriolisAt(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
    toKdlJoints(q, kq_);
    toKdlJoints(qd, kqd_);
    dyn_.JntToCoriolis(kq_, kqd_, kc_);
    c_ = kc_.data;
  }
  void calcJacobianAt(const Eigen::VectorXd& q) const {
    toKdlJoints(q, kq_);
    jac_solver_.JntToJac(kq_, kJ_);
    J_ = kJ_.data;
  }

  // H^-1 F (n x m) and A = F^T H^-1 F (m x m) for the current contacts; needs llt_ of H.
  void calcHinvF() {
    for (int k = 0; k < m_; ++k) {
      HinvF_.col(k).setZero();
      HinvF_(joint(k), k) = sign(k);
      llt_.solveInPlace(HinvF_.col(k));
    }
    for (int r = 0; r < m_; ++r) {
      for (int k = 0; k < m_; ++k) A_(r, k) = sign(r) * HinvF_(joint(r), k);
    }
  }

  // qdd_ = H^-1 (tau_hat + F alpha) at (q, qd), eq. 8 with 12-19.
  // With mass_matrix_ready, H_ and llt_ already hold H(q) and its factor.
  void calcAcceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Vector6d& w,
                        bool mass_matrix_ready) {
    if (!mass_matrix_ready) calcMassMatrixAt(q);
    calcCoriolisAt(q, qd);
    calcJacobianAt(q);
    // tau_hat = J^T w - d_jnt qd - J^T D J qd - c   (eq. 7, 9, 11, 12)
    v_RE_.noalias() = J_ * qd;
    cart_.noalias() = w - damping_.cwiseProduct(v_RE_);
    tau_hat_.noalias() = J_.transpose() * cart_;
    tau_hat_ -= params_.d_joint * qd + c_;
    if (!mass_matrix_ready) llt_.compute(H_);
    qdd_free_ = tau_hat_;
    llt_.solveInPlace(qdd_free_);
    qdd_ = qdd_free_;
    if (m_ > 0) {
      calcHinvF();
      for (int i = 0; i < m_; ++i) b_[i] = sign(i) * qdd_free_[joint(i)];
      if (!lcp_.solve(A_.topLeftCorner(m_, m_), b_.head(m_), x_.head(m_))) lcp_failed_ = true;
      qdd_.noalias() += HinvF_.leftCols(m_) * x_.head(m_);
    }
  }

  // Eq. 14, 16: the joints at (within the tolerance of) a limit, with the sign of the limit.
  void updateContacts() {
    m_ = 0;
    const double tol = params_.limit_contact_tolerance;
    for (int i = 0; i < n_; ++i) {
      const LimitState ls = detail::classifyLimit(model_->getJoint(i), q_[i], tol);
      limit_states_[static_cast<size_t>(i)] = ls;
      if (ls != LimitState::kFree) {
        contact_joint_[static_cast<size_t>(m_)] = i;
        contact_sign_[static_cast<size_t>(m_)] = ls == LimitState::kAtUpper ? -1.0 : 1.0;
        ++m_;
      }
    }
  }

  void updatePose() {
    toKdlJoints(q_, kq_);
    fk_solver_.JntToCart(kq_, kX_);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) X_RE_.linear()(r, c) = kX_.M(r, c);
      X_RE_.translation()[r] = kX_.p(r);
    }
  }

  KDL::Chain chain_;
  // KDL's solvers and our scratch buffers are not const; the analysis calls are, so they are
  // mutable (the state q_, qd_ is never touched by them).
  mutable KDL::ChainDynParam dyn_;
  mutable KDL::ChainJntToJacSolver jac_solver_;
  KDL::ChainFkSolverPos_recursive fk_solver_;
  mutable KDL::JntArray kq_, kqd_, kc_;
  mutable KDL::JntSpaceInertiaMatrix kH_;
  mutable KDL::Jacobian kJ_;
  KDL::Frame kX_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  LcpSolver lcp_;

  mutable Eigen::MatrixXd H_;
  mutable Jacobian J_;
  mutable Eigen::VectorXd c_;
  // qdd_free_: H^-1 tau_hat, the acceleration without the limits (rad/s^2 or m/s^2); qdd_: with
  // them.
  Eigen::VectorXd tau_hat_, qdd_free_, qdd_, q_stage_, qd_stage_, k_qd_sum_, k_qdd_sum_, q0_, qd0_;
  Vector6d damping_, v_RE_, cart_;
  Eigen::MatrixXd HinvF_, A_;
  Eigen::VectorXd b_, x_;
  std::vector<int> contact_joint_;
  std::vector<double> contact_sign_;
  int m_ = 0;

  bool lcp_failed_ = false;
};

}  // namespace

std::unique_ptr<Engine> makeReferenceEngine(std::shared_ptr<const RobotModel> model,
                                            const TwinParameters& params) {
  return std::make_unique<ReferenceEngine>(std::move(model), params);
}

}  // namespace haptictwin
