#include "haptictwin/twin.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "haptictwin/adapter.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/util/invariant.hpp"

namespace haptictwin {

const char* toString(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kWrenchNotFinite:
      return "wrench not finite";
    case StepStatus::kWrenchAbsurd:
      return "wrench beyond plausibility limits";
    case StepStatus::kBadTimeStep:
      return "bad time step";
    case StepStatus::kEngineFailed:
      return "engine step failed, state held";
  }
  return "unknown";
}

Twin::Twin(std::shared_ptr<const RobotModel> model, const TwinParameters& params,
           const TwinPlacement& placement, const Eigen::VectorXd& q0, OutOfLimits out_of_limits,
           const EngineOptions& engine)
    : Twin(model, makeEngine(model, params, engine), placement, q0, out_of_limits) {}

Twin::Twin(std::shared_ptr<const RobotModel> model, std::unique_ptr<Engine> engine,
           const TwinPlacement& placement, const Eigen::VectorXd& q0, OutOfLimits out_of_limits)
    : model_(std::move(model)), placement_(placement), engine_(std::move(engine)) {
  if (!model_ || !engine_ || &engine_->getModel() != model_.get()) {
    throw std::invalid_argument("Twin: model or engine is null, or the engine has another model");
  }
  params_ = engine_->getParameters();
  params_.validate();
  if (!placement_.X_HR.matrix().allFinite() || !placement_.X_EF.matrix().allFinite()) {
    throw ParameterError("twin placement: X_HR or X_EF is not finite");
  }
  for (const auto& [name, X] :
       {std::pair<const char*, const Eigen::Isometry3d&>{"X_HR", placement_.X_HR},
        {"X_EF", placement_.X_EF}}) {
    if (X.translation().stableNorm() > kMaxPlacementTranslation_m) {
      std::ostringstream msg;
      msg << "twin placement: " << name << " is " << X.translation().stableNorm()
          << " m from its origin, beyond " << kMaxPlacementTranslation_m
          << " m (kMaxPlacementTranslation_m): x, y, z are in m";
      throw ParameterError(msg.str());
    }
  }
  reset(q0.size() == 0 ? model_->getDefaultConfiguration() : q0, out_of_limits);
}

void Twin::stopMotion() noexcept {
  engine_->stopMotion();
  wrench_E_R_.setZero();
}

void Twin::reset(const Eigen::VectorXd& q, OutOfLimits out_of_limits) {
  const Eigen::VectorXd q_checked = model_->checkConfiguration(q, out_of_limits);
  engine_->setState(engine_->getTime(), q_checked, Eigen::VectorXd::Zero(model_->getNumJoints()));
  wrench_E_R_.setZero();
  last_status_ = StepStatus::kOk;
  updateSetpoint();
}

void Twin::updateSetpoint() {
  X_HF_setpoint_ = calcX_HF_setpoint(placement_.X_HR, engine_->getX_RE(), placement_.X_EF);
}

double Twin::getMaxTimeStep() const {
  return std::min(params_.max_dt_s, getStableTimeStep());
}

namespace {

// `v` (> 0) to 3 significant digits, rounded down (`up`: up), as text a user can type: the dt
// shown is then accepted, the rate shown enough.
std::string typeable(double v, bool up) {
  const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2.0);
  std::ostringstream s;
  s.precision(3);
  s << (up ? std::ceil(v / unit) : std::floor(v / unit)) * unit;
  return s.str();
}

}  // namespace

void Twin::checkTimeStep(double dt_s, const ParameterNamer& name) const {
  if (dt_s > 0.0 && dt_s <= getMaxTimeStep()) return;
  const auto named = [&name](const std::string& field) { return name ? name(field) : field; };
  std::ostringstream msg;
  msg << "time step dt = " << dt_s << " s";
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    msg << ": must be positive and finite";
  } else if (params_.max_dt_s <= getStableTimeStep()) {  // max_dt_s is the tighter bound
    msg << " exceeds " << named("max_dt_s") << " = " << params_.max_dt_s
        << " s: use a shorter time step";
  } else if (const StepBounds& b = engine_->getStepBounds(); b.limiting_contact) {
    // The contact sets the bound (docs/contact.md, "Limits of the model").
    const std::string field = b.limiting_contact;
    const double value = b.limiting_contact_value;
    msg << " exceeds the stable time step " << b.stable_dt_s << " s of the twin of '"
        << model_->getRobotName() << "' in contact (link of joint '"
        << model_->getJoint(b.limiting_joint).name << "', effective mass "
        << b.contact_effective_mass_kg << " kg";
    // The stiffness' bound holds at any force; the uncapped terms are taken at max_force_N.
    if (field != "stiffness_Npm3") {
      msg << ", against " << named("max_force_N") << " = " << params_.max_force_N << " N";
    }
    msg << "): use " << named("dt") << " " << typeable(b.stable_dt_s, false) << " s or less, or "
        << (field == "transition_velocity_mps" ? "raise " : "lower ")
        // As the damping below: named by the caller's namer (an app's option, "--contact-..." on
        // a command line, "contact-..." for a manifest key), by its option without one.
        << (name ? named(field) : std::string(contactOptionOf(b.limiting_contact))) << " (now "
        << value << ")";
  } else {
    const std::string damping = b.limiting_damping;
    const double damping_value = damping == "d_cart_p_Nspm"          ? params_.d_cart_p_Nspm
                                 : damping == "d_cart_theta_Nmsprad" ? params_.d_cart_theta_Nmsprad
                                                                     : params_.d_joint;
    msg << " exceeds the stable time step " << b.stable_dt_s << " s of the twin of '"
        << model_->getRobotName() << "' (half the explicit bound 2 / lambda_max(M^-1 D); its "
        << "fastest mode is at joint '" << model_->getJoint(b.limiting_joint).name
        << "', damped mostly by " << named(damping) << "): use " << named("dt") << " "
        << typeable(b.stable_dt_s, false) << " s or less (a rate of "
        << typeable(1.0 / b.stable_dt_s, true) << " Hz or more), or raise the artificial inertia ("
        << describeParameter(name, "I_main_kgm2", params_.I_main_kgm2, "kg m^2") << ", "
        << describeParameter(name, "I_other_kgm2", params_.I_other_kgm2, "kg m^2") << ", "
        << describeParameter(name, "m_main_kg", params_.m_main_kg, "kg") << ", "
        << describeParameter(name, "m_other_kg", params_.m_other_kg, "kg") << "), or lower "
        << describeParameter(name, damping, damping_value, "");
  }
  throw ParameterError(msg.str());
}

const Eigen::Isometry3d& Twin::step(double dt_s, const Vector6d& wrench_F_H) noexcept {
  if (!(dt_s > 0.0) || !(dt_s <= getMaxTimeStep())) {  // also refuses NaN
    last_status_ = StepStatus::kBadTimeStep;
    ++num_refused_;
    return X_HF_setpoint_;
  }
  last_status_ = StepStatus::kOk;
  if (!wrench_F_H.allFinite()) {
    last_status_ = StepStatus::kWrenchNotFinite;
  } else if (wrench_F_H.head<3>().norm() > params_.max_force_N ||
             wrench_F_H.tail<3>().norm() > params_.max_moment_Nm) {
    last_status_ = StepStatus::kWrenchAbsurd;
  }
  if (last_status_ == StepStatus::kOk) {
    wrench_E_R_ = calcWrench_E_R(wrench_F_H, placement_.X_HR, engine_->getX_RE(), placement_.X_EF);
    // Finite out, as Engine::step requires: |f| passed the norm check above, whose square
    // overflows to inf (refused) beyond 1.3e154 N, and the moment arm is at most
    // kMaxPlacementTranslation_m (checked at construction), so |r x f| < 1e161 N m.
    HAPTICTWIN_INVARIANT(wrench_E_R_.allFinite(), "Twin: the adapter made a non-finite wrench");
  } else {
    wrench_E_R_.setZero();
    ++num_refused_;
  }
  const std::uint64_t failed_before = engine_->getNumFailedSteps();
  engine_->step(dt_s, wrench_E_R_);
  if (engine_->getNumFailedSteps() != failed_before) last_status_ = StepStatus::kEngineFailed;
  HAPTICTWIN_INVARIANT(
      engine_->getQ().size() == model_->getNumJoints() &&
          engine_->getQd().size() == model_->getNumJoints() &&
          engine_->getLimitStates().size() == static_cast<std::size_t>(model_->getNumJoints()),
      "Twin: the engine's state is not sized for the twin's model");
  updateSetpoint();
  HAPTICTWIN_INVARIANT(X_HF_setpoint_.matrix().allFinite(), "Twin: the setpoint is not finite");
  return X_HF_setpoint_;
}

}  // namespace haptictwin
