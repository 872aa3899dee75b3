// The Simbody engine: the chain as a SimTK::MultibodySystem of Pin/Slider mobilizers carrying
// the artificial inertia, joint limits with the physics of HardStopUpper/HardStopLower unilateral
// contacts, one fixed step per control cycle, taken by our allocation-free StopStepper (the
// physics of Simbody's SemiExplicitEulerTimeStepper, which remains selectable and is the only
// one that needs the HardStops in the system). See docs/simbody-engine.md.
#include <Simbody.h>

#include <cmath>
#include <limits>

#include "clamp_to_limits.hpp"
#include "contact_system.hpp"
#include "engine_base.hpp"
#include "limit_state.hpp"
#include "simbody_conversions.hpp"
#include "stop_stepper.hpp"
#include "twin_force_subsystem.hpp"

#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/model/artificial_inertia.hpp"

namespace haptictwin {
namespace {

using detail::toIsometry;
using detail::toTransform;
using detail::toVec3;

// A rotation whose `from` axis (z for Pin, x for Slider) is mapped onto the unit vector `axis`.
Eigen::Isometry3d alignAxis(const Eigen::Vector3d& from, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(from, axis).toRotationMatrix();
  return X;
}

class SimbodyEngine final : public detail::EngineBase {
 public:
  SimbodyEngine(std::shared_ptr<const RobotModel> model, const TwinParameters& params,
                const SimbodySolverOptions& solver, std::shared_ptr<const ContactModel> contact)
      : EngineBase(std::move(model), params), solver_(solver), matter_(system_) {
    buildSystem(std::move(contact));
    setState(0.0, model_->getDefaultConfiguration(), Eigen::VectorXd::Zero(n_));
    // On a scratch State: setting q there costs a realization, a full setState() ten times more.
    bounds_ =
        calcStepBounds(*model_, params_,
                       [this, s = system_.getDefaultState()](
                           const Eigen::VectorXd& q, Eigen::MatrixXd& M, Jacobian& J) mutable {
                         for (int i = 0; i < n_; ++i) {
                           bodies_[static_cast<size_t>(i)].setOneQ(s, 0, q[i]);
                         }
                         system_.realize(s, SimTK::Stage::Position);
                         M = massMatrixAt(s);
                         J = jacobianAt(s);
                       });
    if (contact_) {
      addContactStepBounds(
          *model_, params_, contact_->getModel(),
          [this, s = system_.getDefaultState()](
              const Eigen::VectorXd& q, const std::vector<Eigen::Vector3d>& p_B, Eigen::MatrixXd& M,
              std::vector<Eigen::MatrixXd>& J) mutable {
            for (int i = 0; i < n_; ++i) bodies_[static_cast<size_t>(i)].setOneQ(s, 0, q[i]);
            system_.realize(s, SimTK::Stage::Position);
            M = massMatrixAt(s);
            J.assign(static_cast<size_t>(n_), Eigen::MatrixXd::Zero(3, n_));
            SimTK::Matrix JS;
            for (int i = 0; i < n_; ++i) {
              matter_.calcStationJacobian(s,
                                          bodies_[static_cast<size_t>(i)].getMobilizedBodyIndex(),
                                          toVec3(p_B[static_cast<size_t>(i)]), JS);
              for (int r = 0; r < 3; ++r)
                for (int c = 0; c < n_; ++c) J[static_cast<size_t>(i)](r, c) = JS(r, c);
            }
          },
          bounds_);
      contact_->setBodyMasses(bounds_.contact_body_mass_kg);
    }
    guard_ = detail::StepGuard(n_, bounds_.max_speed);
  }

  const char* getName() const override { return "simbody"; }

  const ContactReport& getContactReport() const override { return contact_report_; }

  void setState(double time_s, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override {
    model_->checkConfiguration(q);
    model_->checkVelocity(qd);
    guard_.checkStartSpeed(qd);
    SimTK::State s = system_.getDefaultState();
    s.setTime(time_s);
    for (int i = 0; i < n_; ++i) {
      bodies_[static_cast<size_t>(i)].setOneQ(s, 0, q[i]);
      bodies_[static_cast<size_t>(i)].setOneU(s, 0, qd[i]);
    }
    if (simbody_stepper_) {
      simbody_stepper_->initialize(s);
    } else {
      state_ = s;
      stop_stepper_->prepare(state_);
    }
    clock_.reset(time_s);
    readOutputs();
  }

  // In place, unlike setState(): the State keeps its cache entries, so nothing is allocated.
  void stopMotion() noexcept override {
    qd_.setZero();
    try {
      SimTK::State& s = updState();
      for (int i = 0; i < n_; ++i) s.updU()[u_index_[static_cast<size_t>(i)]] = 0.0;
      // The contact report at zero speed without Simbody's force evaluation (it allocates):
      // the springs' elastic part at the unchanged q (ContactSystem::report, at_rest).
      readOutputs(/*at_rest=*/true);
    } catch (...) {
      // Setting speeds and realizing Position at a q that was already realized does not throw.
    }
  }

  Eigen::MatrixXd calcMassMatrix() const override {
    return massMatrixAt(realized(SimTK::Stage::Position));
  }

  Eigen::VectorXd calcBiasTorques() const override {
    const SimTK::State& s = realized(SimTK::Stage::Velocity);
    SimTK::Vector residual;
    matter_.calcResidualForceIgnoringConstraints(
        s, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(), SimTK::Vector(), residual);
    Eigen::VectorXd c(n_);
    for (int i = 0; i < n_; ++i) c[i] = residual[i];
    return c;
  }

  Jacobian calcJacobian() const override { return jacobianAt(realized(SimTK::Stage::Position)); }

  double calcKineticEnergy() const override {
    return matter_.calcKineticEnergy(realized(SimTK::Stage::Velocity));
  }

 private:
  void takeStep(double dt_s, const Vector6d& wrench_E_R) noexcept override {
    guard_.save(clock_, q_, qd_, X_RE_);
    try {
      forces_->setWrench_E_R(SimTK::Vec3(wrench_E_R[0], wrench_E_R[1], wrench_E_R[2]),
                             SimTK::Vec3(wrench_E_R[3], wrench_E_R[4], wrench_E_R[5]));
      SimTK::State& s = updState();
      // The contact's caps depend on dt (ContactSystem::setStepSize): a new dt recomputes the
      // contact forces cached at Velocity (once: dt stays the same from cycle to cycle).
      if (contact_ && contact_->setStepSize(dt_s)) {
        s.invalidateAllCacheAtOrAbove(SimTK::Stage::Velocity);
      }
      // Dynamics may be realized with the previous wrench; force a re-evaluation.
      s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
      if (simbody_stepper_) {
        simbody_stepper_->stepTo(s.getTime() + dt_s);
        clampToLimits(s);
      } else if (!stop_stepper_->step(s, dt_s)) {  // clamps, too
        restoreState();
        return;
      }
      clock_.advance(dt_s);
      readOutputs();
      if (!guard_.accepts(q_, qd_, X_RE_)) restoreState();
    } catch (...) {
      restoreState();
    }
  }

  // H(q) and J(q) at a State realized through Position.
  Eigen::MatrixXd massMatrixAt(const SimTK::State& s) const {
    SimTK::Matrix M;
    matter_.calcM(s, M);
    Eigen::MatrixXd H(n_, n_);
    for (int r = 0; r < n_; ++r)
      for (int c = 0; c < n_; ++c) H(r, c) = M(r, c);
    return H;
  }

  Jacobian jacobianAt(const SimTK::State& s) const {
    SimTK::Matrix JF;  // 6 x n, rows [w; v]
    matter_.calcFrameJacobian(s, bodies_.back().getMobilizedBodyIndex(), p_CE_, JF);
    Jacobian J(6, n_);
    for (int c = 0; c < n_; ++c) {
      for (int k = 0; k < 3; ++k) {
        J(k, c) = JF(3 + k, c);
        J(3 + k, c) = JF(k, c);
      }
    }
    return J;
  }

  void buildSystem(std::shared_ptr<const ContactModel> contact) {
    const std::vector<BodyInertia> inertia = calcArtificialInertia(*model_, params_);
    const bool stop_stepper = solver_.stepper == SimbodySolverOptions::Stepper::kStopStepper;
    std::vector<int> limited;  // joints with position limits
    SimTK::MobilizedBody parent = matter_.Ground();
    for (int i = 0; i < n_; ++i) {
      const Joint& j = model_->getJoint(i);
      const BodyInertia& bi = inertia[static_cast<size_t>(i)];
      const SimTK::Vec3 com = toVec3(bi.p_com);
      SimTK::Mat33 I;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) I(r, c) = bi.I_com(r, c);
      // MassProperties wants the inertia about the body origin.
      const SimTK::Inertia I_about_origin = SimTK::Inertia(I).shiftFromMassCenter(com, bi.mass_kg);
      const SimTK::Body::Rigid body(SimTK::MassProperties(bi.mass_kg, com, I_about_origin));

      // Pin turns about z of its F/M frames, Slider moves along x: rotate both frames so that
      // axis maps onto the URDF axis. Body frame = URDF child-link frame C_i.
      const bool prismatic = j.type == JointType::kPrismatic;
      const Eigen::Isometry3d X_JM =
          alignAxis(prismatic ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ(), j.axis);
      const SimTK::Transform X_PF = toTransform(j.X_PJ * X_JM);
      const SimTK::Transform X_BM = toTransform(X_JM);
      SimTK::MobilizedBody mobod =
          prismatic ? SimTK::MobilizedBody(SimTK::MobilizedBody::Slider(parent, X_PF, body, X_BM))
                    : SimTK::MobilizedBody(SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM));
      if (j.hasPositionLimits()) limited.push_back(i);
      // Simbody's stepper needs the limits as HardStops. Ours treats them itself, and their
      // (never enabled) constraints would cost Simbody's constraint loops in every stage.
      if (j.hasPositionLimits() && !stop_stepper) {
        // Restitution 0: the compression phase only, no rebound (paper eq. 20-22).
        matter_.adoptUnilateralContact(  // the subsystem owns them
            new SimTK::HardStopUpper(mobod, SimTK::MobilizerQIndex(0), j.upper, 0.0));
        matter_.adoptUnilateralContact(
            new SimTK::HardStopLower(mobod, SimTK::MobilizerQIndex(0), j.lower, 0.0));
      }
      bodies_.push_back(mobod);
      parent = mobod;
    }
    p_CE_ = toVec3(model_->getX_CE().translation());
    X_CE_ = toTransform(model_->getX_CE());
    // Only with a model: the free engine's system stays exactly what it was.
    if (contact) {
      contact_ =
          std::make_unique<detail::ContactSystem>(system_, matter_, bodies_, std::move(contact));
    }
    forces_ = std::make_unique<detail::TwinForceSubsystem>(system_, bodies_, p_CE_, params_);
    system_.realizeTopology();

    SimTK::State s = system_.getDefaultState();
    system_.realizeModel(s);
    std::vector<detail::JointCoordinate> coordinates;
    for (const SimTK::MobilizedBody& b : bodies_) {
      q_index_.push_back(b.getFirstQIndex(s));
      u_index_.push_back(b.getFirstUIndex(s));
      coordinates.push_back({q_index_.back(), u_index_.back()});
    }

    if (stop_stepper) {
      std::vector<detail::JointStops> stops;
      for (const int i : limited) {
        const Joint& j = model_->getJoint(i);
        stops.push_back(
            {q_index_[static_cast<size_t>(i)], u_index_[static_cast<size_t>(i)], j.lower, j.upper});
      }
      stop_stepper_ = std::make_unique<detail::StopStepper>(
          system_, std::move(coordinates), std::move(stops), params_.limit_contact_tolerance);
      return;
    }
    simbody_stepper_ = std::make_unique<SimTK::SemiExplicitEulerTimeStepper>(system_);
    simbody_stepper_->setConstraintTolerance(params_.limit_contact_tolerance);
    simbody_stepper_->setRestitutionModel(SimTK::SemiExplicitEulerTimeStepper::NoRestitution);
    simbody_stepper_->setInducedImpactModel(SimTK::SemiExplicitEulerTimeStepper::Simultaneous);
    // We clamp q onto the limits after each step (paper Algorithm 1, line 14) instead.
    simbody_stepper_->setPositionProjectionMethod(
        SimTK::SemiExplicitEulerTimeStepper::NoPositionProjection);
    // PGS at a tight tolerance: Simbody's default PLUS solver was seen to engage the wrong set
    // of stops when several are near at once (docs/simbody-engine.md).
    if (solver_.solver == SimbodySolverOptions::Solver::kPlus) {
      simbody_stepper_->setImpulseSolverType(SimTK::SemiExplicitEulerTimeStepper::PLUS);
      return;  // initialize() creates it with Simbody's defaults
    }
    simbody_stepper_->setImpulseSolverType(SimTK::SemiExplicitEulerTimeStepper::PGS);
    auto* pgs =
        new SimTK::PGSImpulseSolver(simbody_stepper_->getDefaultFrictionTransitionVelocityInUse());
    pgs->setConvergenceTol(solver_.pgs_convergence_tol);
    pgs->setMaxIterations(solver_.pgs_max_iterations);
    simbody_stepper_->setImpulseSolver(pgs);  // the stepper owns it
  }

  // Paper Algorithm 1, line 14, after Simbody's stepper (ours clamps in StopStepper::step).
  void clampToLimits(SimTK::State& s) const {
    for (int i = 0; i < n_; ++i) {
      const SimTK::QIndex qx = q_index_[static_cast<size_t>(i)];
      const double q = s.getQ()[qx];
      const double clamped = detail::clampToLimits(q, model_->getJoint(i));
      if (clamped != q) s.updQ()[qx] = clamped;  // updQ() invalidates the realized cache
    }
  }

  const SimTK::State& getState() const {
    return simbody_stepper_ ? simbody_stepper_->getState() : state_;
  }
  SimTK::State& updState() { return simbody_stepper_ ? simbody_stepper_->updState() : state_; }

  // Copies the stepper state into our Eigen outputs (no allocation: sizes are fixed). `at_rest`:
  // u was just zeroed at an unchanged q (stopMotion), the contact report is evaluated at zero
  // speed without asking Simbody for forces.
  void readOutputs(bool at_rest = false) {
    const SimTK::State& s = getState();
    system_.realize(s, SimTK::Stage::Position);
    for (int i = 0; i < n_; ++i) {
      q_[i] = s.getQ()[q_index_[static_cast<size_t>(i)]];
      qd_[i] = s.getU()[u_index_[static_cast<size_t>(i)]];
      limit_states_[static_cast<size_t>(i)] =
          detail::classifyLimit(model_->getJoint(i), q_[i], params_.limit_contact_tolerance);
    }
    toIsometry(bodies_.back().getBodyTransform(s) * X_CE_, X_RE_);
    if (contact_) contact_->report(s, contact_report_, at_rest);
  }

  // A failed step: back to the state from before it (the guard's copies), counted once.
  void restoreState() noexcept {
    guard_.restore(clock_, q_, qd_, X_RE_);
    try {
      SimTK::State& s = updState();
      for (int i = 0; i < n_; ++i) {
        s.updQ()[q_index_[static_cast<size_t>(i)]] = q_[i];
        s.updU()[u_index_[static_cast<size_t>(i)]] = qd_[i];
      }
      readOutputs();
    } catch (...) {
      // The outputs are already the last accepted state.
    }
  }

  const SimTK::State& realized(SimTK::Stage stage) const {
    const SimTK::State& s = getState();
    system_.realize(s, stage);
    return s;
  }

  SimbodySolverOptions solver_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  std::unique_ptr<detail::TwinForceSubsystem> forces_;  // a handle: system_ owns the subsystem
  std::vector<SimTK::MobilizedBody> bodies_;
  std::vector<SimTK::QIndex> q_index_;
  std::vector<SimTK::UIndex> u_index_;
  SimTK::Vec3 p_CE_;
  SimTK::Transform X_CE_;
  // Exactly one of the two steps the state: ours (with state_) or Simbody's (owns its state).
  std::unique_ptr<detail::StopStepper> stop_stepper_;
  SimTK::State state_;
  std::unique_ptr<SimTK::SemiExplicitEulerTimeStepper> simbody_stepper_;
  std::unique_ptr<detail::ContactSystem> contact_;  // null: free space
  ContactReport contact_report_;
};

}  // namespace

std::unique_ptr<Engine> makeSimbodyEngine(std::shared_ptr<const RobotModel> model,
                                          const TwinParameters& params,
                                          const SimbodySolverOptions& solver,
                                          std::shared_ptr<const ContactModel> contact) {
  if (!(solver.pgs_convergence_tol > 0.0) || solver.pgs_max_iterations < 1) {
    throw ParameterError(
        "Simbody PGS solver: convergence tolerance must be > 0 and the "
        "iteration cap >= 1");
  }
  if (contact) contact->params.validate();
  return std::make_unique<SimbodyEngine>(std::move(model), params, solver, std::move(contact));
}

}  // namespace haptictwin
