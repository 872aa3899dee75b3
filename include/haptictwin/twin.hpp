// The twin: adapter + engine + parameters. step() is the one call a control loop makes per
// cycle: measured wrench at the flange in -> flange pose setpoint out (paper Fig. 3). The
// wrench's sign is defined once, in wrench_sign.hpp; what the operator feels (the felt mass) in
// felt_mass.hpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/engine_options.hpp"
#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/twin_parameters.hpp"

namespace haptictwin {

/// Where the twin sits relative to the haptic robot (paper Fig. 2).
struct TwinPlacement {
  /// Pose of the twin base R in the haptic robot base H (m).
  Eigen::Isometry3d X_HR = Eigen::Isometry3d::Identity();
  /// Pose of the haptic robot flange F (the force/torque sensor) in the twin's end effector E
  /// (m): the handle linkage.
  Eigen::Isometry3d X_EF = Eigen::Isometry3d::Identity();
};

/// Farthest translation of X_HR or X_EF (m) a Twin accepts: far beyond any work cell, and small
/// enough that the wrench shift and the setpoint of eq. 4 and 23 stay finite (a moment arm of
/// 1e6 m times any force whose norm is finite).
inline constexpr double kMaxPlacementTranslation_m = 1e6;

/// How the last step() treated its input.
enum class StepStatus : std::uint8_t {
  kOk = 0,
  kWrenchNotFinite,  ///< NaN/Inf in the wrench: zero wrench applied instead
  kWrenchAbsurd,     ///< |f| > max_force_N or |m| > max_moment_Nm: zero wrench applied instead
  kBadTimeStep,      ///< dt not in (0, getMaxTimeStep()] or not finite: state held, nothing
                     ///< integrated
  kEngineFailed,     ///< the engine failed the step (solver failure, non-finite or implausible
                     ///< state; Engine::step): state held, setpoint unchanged
};
const char* toString(StepStatus status);

class Twin {
 public:
  /// Builds the twin and puts it at rest at q0 (rad or m; empty: the model's default
  /// configuration). A joint of q0 outside its limits throws ConfigurationError unless
  /// `out_of_limits` is kClamp, so the twin never starts with a jump. Throws ParameterError for
  /// invalid parameters or a non-finite placement, ModelError for a model whose mass matrix or
  /// Jacobian is not finite (calcStepBounds). `engine` chooses the engine and its settings (an
  /// EngineKind alone: that engine with its defaults).
  Twin(std::shared_ptr<const RobotModel> model, const TwinParameters& params,
       const TwinPlacement& placement, const Eigen::VectorXd& q0 = Eigen::VectorXd(),
       OutOfLimits out_of_limits = OutOfLimits::kReject, const EngineOptions& engine = {});
  /// The same on an engine made elsewhere (a test double, or one EngineOptions cannot make); its
  /// model must be `model` (std::invalid_argument otherwise) and its parameters become the twin's.
  Twin(std::shared_ptr<const RobotModel> model, std::unique_ptr<Engine> engine,
       const TwinPlacement& placement, const Eigen::VectorXd& q0 = Eigen::VectorXd(),
       OutOfLimits out_of_limits = OutOfLimits::kReject);

  /// One control cycle of dt_s seconds: wrench_F_H = [f (N); m (N m)], the wrench the operator
  /// applies to the handle, measured at F, expressed in H (the sign: wrench_sign.hpp) -> eq. 3-4
  /// -> engine step -> eq. 23. Returns the new flange setpoint X_HF*. Never
  /// throws; invalid input is refused as described in StepStatus and counted, a failed engine
  /// step is reported as kEngineFailed (getNumFailedSteps()). The setpoint is always finite.
  const Eigen::Isometry3d& step(double dt_s, const Vector6d& wrench_F_H) noexcept;

  /// Puts the twin at rest at q (same checks as the constructor), time unchanged.
  void reset(const Eigen::VectorXd& q, OutOfLimits out_of_limits = OutOfLimits::kReject);

  /// Stops the twin where it is: qd = 0 at the current q, time and setpoint unchanged (the
  /// real-time node's freezes). Never throws or allocates (Engine::stopMotion).
  void stopMotion() noexcept;

  const RobotModel& getModel() const { return *model_; }
  const TwinParameters& getParameters() const { return params_; }
  const TwinPlacement& getPlacement() const { return placement_; }
  const Engine& getEngine() const { return *engine_; }

  double getTime() const { return engine_->getTime(); }
  const Eigen::VectorXd& getQ() const { return engine_->getQ(); }
  const Eigen::VectorXd& getQd() const { return engine_->getQd(); }
  const Eigen::Isometry3d& getX_RE() const { return engine_->getX_RE(); }
  const std::vector<LimitState>& getLimitStates() const { return engine_->getLimitStates(); }
  /// The latest flange setpoint X_HF* (eq. 23).
  const Eigen::Isometry3d& getX_HF_setpoint() const { return X_HF_setpoint_; }
  /// The wrench the last step applied at E in R (zero when the input was refused).
  const Vector6d& getWrench_E_R() const { return wrench_E_R_; }

  StepStatus getLastStepStatus() const { return last_status_; }
  /// Number of steps whose input was refused since construction.
  std::uint64_t getNumRefusedSteps() const { return num_refused_; }
  /// Number of steps the engine failed (kEngineFailed) since construction; 0 in a good run.
  std::uint64_t getNumFailedSteps() const { return engine_->getNumFailedSteps(); }

  /// The longest stable time step of the explicit step for this model and these parameters (s;
  /// StepBounds::stable_dt_s, docs/twin-parameters.md).
  double getStableTimeStep() const { return engine_->getStepBounds().stable_dt_s; }
  /// The longest time step step() accepts: min(max_dt_s, getStableTimeStep()) (s).
  double getMaxTimeStep() const;
  /// Throws ParameterError when step() would refuse dt_s, naming dt, the bound and what to
  /// change. For apps, before the first step. `name` names dt ("dt") and the parameters
  /// ("I_main_kgm2") as a user types them ("--dt", "--I-main"); empty: those neutral names.
  void checkTimeStep(double dt_s, const ParameterNamer& name = {}) const;

 private:
  void updateSetpoint();

  std::shared_ptr<const RobotModel> model_;
  TwinParameters params_;
  TwinPlacement placement_;
  std::unique_ptr<Engine> engine_;
  Eigen::Isometry3d X_HF_setpoint_ = Eigen::Isometry3d::Identity();
  Vector6d wrench_E_R_ = Vector6d::Zero();
  StepStatus last_status_ = StepStatus::kOk;
  std::uint64_t num_refused_ = 0;
};

}  // namespace haptictwin
