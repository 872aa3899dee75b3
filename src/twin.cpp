#include "haptictwin/twin.hpp"

#include <cmath>
#include <stdexcept>

#include "haptictwin/adapter.hpp"

namespace haptictwin {

const char* toString(EngineKind kind) {
  switch (kind) {
    case EngineKind::kSimbody:
      return "simbody";
    case EngineKind::kReference:
      return "reference";
  }
  return "unknown";
}

EngineKind parseEngineKind(const std::string& name) {
  if (name == "simbody") return EngineKind::kSimbody;
  if (name == "reference") return EngineKind::kReference;
  throw std::invalid_argument("unknown engine '" + name + "' (known: simbody, reference)");
}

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
  }
  return "unknown";
}

namespace {

std::unique_ptr<Engine> makeEngine(EngineKind kind, std::shared_ptr<const RobotModel> model,
                                   const TwinParameters& params) {
  switch (kind) {
    case EngineKind::kSimbody:
      return makeSimbodyEngine(std::move(model), params);
    case EngineKind::kReference:
      return makeReferenceEngine(std::move(model), params);
  }
  throw std::invalid_argument("unknown engine kind");
}

}  // namespace

Twin::Twin(std::shared_ptr<const RobotModel> model, const TwinParameters& params,
           const TwinPlacement& placement, const Eigen::VectorXd& q0, OutOfLimits out_of_limits,
           EngineKind engine)
    : model_(std::move(model)), params_(params), placement_(placement) {
  if (!model_) throw std::invalid_argument("Twin: model is null");
  params_.validate();
  engine_ = makeEngine(engine, model_, params_);
  q_hold_ = Eigen::VectorXd::Zero(model_->getNumJoints());
  qd_zero_ = Eigen::VectorXd::Zero(model_->getNumJoints());
  reset(q0.size() == 0 ? model_->getDefaultConfiguration() : q0, out_of_limits);
}

void Twin::stopMotion() noexcept {
  q_hold_ = engine_->getQ();
  try {
    engine_->setState(engine_->getTime(), q_hold_, qd_zero_);
  } catch (...) {
    // q came from the engine itself, within its limits: setState has nothing to refuse.
  }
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

const Eigen::Isometry3d& Twin::step(double dt_s, const Vector6d& wrench_F_H) noexcept {
  if (!(dt_s > 0.0) || !(dt_s <= params_.max_dt_s)) {  // also refuses NaN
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
  } else {
    wrench_E_R_.setZero();
    ++num_refused_;
  }
  engine_->step(dt_s, wrench_E_R_);
  updateSetpoint();
  return X_HF_setpoint_;
}

}  // namespace haptictwin
