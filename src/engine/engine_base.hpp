// What both engines keep and report the same way: model, parameters, clock, q, qd, the pose of
// E, the limit states, the step guard and the step bounds; and Engine::step's contract, checked
// around each engine's own step (HAPTICTWIN_INVARIANT: compiled out of Release builds).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "kahan_clock.hpp"
#include "step_guard.hpp"

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/util/invariant.hpp"

namespace haptictwin::detail {

class EngineBase : public Engine {
 public:
  /// Checks the caller's guarantees (dt_s > 0 and finite, a finite wrench), takes the engine's
  /// step, and checks that the state it leaves is finite (the guard restores a failed step).
  void step(double dt_s, const Vector6d& wrench_E_R) noexcept final {
    HAPTICTWIN_INVARIANT(dt_s > 0.0 && std::isfinite(dt_s),
                         "Engine::step: dt_s must be positive and finite (the caller guarantees)");
    HAPTICTWIN_INVARIANT(wrench_E_R.allFinite(),
                         "Engine::step: wrench_E_R must be finite (the caller guarantees)");
    HAPTICTWIN_INVARIANT(
        q_.size() == n_ && qd_.size() == n_ && limit_states_.size() == static_cast<std::size_t>(n_),
        "Engine: q, qd or the limit states are not sized for the model");
    takeStep(dt_s, wrench_E_R);
    HAPTICTWIN_INVARIANT(q_.allFinite() && qd_.allFinite() && X_RE_.matrix().allFinite(),
                         "Engine: the state is not finite after a step (the guard restores one)");
  }

  const RobotModel& getModel() const final { return *model_; }
  const TwinParameters& getParameters() const final { return params_; }
  double getTime() const final { return clock_.getTime(); }
  const Eigen::VectorXd& getQ() const final { return q_; }
  const Eigen::VectorXd& getQd() const final { return qd_; }
  const Eigen::Isometry3d& getX_RE() const final { return X_RE_; }
  const std::vector<LimitState>& getLimitStates() const final { return limit_states_; }
  std::uint64_t getNumFailedSteps() const final { return guard_.getNumFailedSteps(); }
  const StepBounds& getStepBounds() const final { return bounds_; }

 protected:
  /// Validates `params` (ParameterError) and sizes the state for the model's joints, at rest at
  /// q = 0; the engine then sets its start state, its bounds and the guard's speed bound.
  EngineBase(std::shared_ptr<const RobotModel> model, const TwinParameters& params)
      : model_(std::move(model)),
        params_(params),
        n_(model_->getNumJoints()),
        q_(Eigen::VectorXd::Zero(n_)),
        qd_(Eigen::VectorXd::Zero(n_)),
        limit_states_(static_cast<std::size_t>(n_), LimitState::kFree),
        guard_(n_, std::numeric_limits<double>::infinity()) {
    params_.validate();
  }

  /// The engine's own step (Engine::step), called within the contract.
  virtual void takeStep(double dt_s, const Vector6d& wrench_E_R) noexcept = 0;

  const std::shared_ptr<const RobotModel> model_;
  const TwinParameters params_;
  const int n_;  // joints
  KahanClock clock_;
  Eigen::VectorXd q_, qd_;  // rad or m, rad/s or m/s
  Eigen::Isometry3d X_RE_ = Eigen::Isometry3d::Identity();
  std::vector<LimitState> limit_states_;
  StepGuard guard_;
  StepBounds bounds_;
};

}  // namespace haptictwin::detail
