// The engine interface: joint-space dynamics of the twin (paper eq. 5-22). The Simbody engine
// (simbody_engine.hpp) implements it; the reference engine (reference_engine.hpp) answers the
// same calls so both can be compared line by line. Engines see only frames R and E; the adapter
// handles H and F. EngineOptions (engine_options.hpp) chooses one.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "haptictwin/contact/contact_model.hpp"
#include "haptictwin/engine/step_bounds.hpp"
#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/twin_parameters.hpp"
#include "haptictwin/types.hpp"

namespace haptictwin {

class Engine {
 public:
  virtual ~Engine() = default;

  /// Short engine name ("simbody", "reference"), for logs and CSV sidecars.
  virtual const char* getName() const = 0;
  virtual const RobotModel& getModel() const = 0;
  virtual const TwinParameters& getParameters() const = 0;

  /// Sets time (s), q (rad or m) and qd (rad/s or m/s). q must already be within the limits
  /// (RobotModel::checkConfiguration) and |qd| within getStepBounds().max_speed
  /// (ConfigurationError otherwise). Not real-time: may allocate and throw.
  virtual void setState(double time_s, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) = 0;

  /// Advances exactly one step of dt_s seconds with the wrench wrench_E_R = [f (N); m (N m)]
  /// acting at E, expressed in R, held constant over the step: impact with the limits that are
  /// touched, constrained dynamics, integration, clamping to the limits. The caller guarantees
  /// dt_s > 0 and finite inputs (Twin::step refuses anything else first; with the invariant
  /// checks compiled in, util/invariant.hpp, a violation aborts); the step is stable for
  /// dt_s <= getStepBounds().stable_dt_s.
  /// A step whose solver fails, or whose q, qd or pose is not finite or whose |qd| exceeds
  /// getStepBounds().max_speed, is a failed step: the state (time, q, qd, pose) is put back to
  /// what it was before the step and getNumFailedSteps() counts it once. Real-time: never
  /// throws; ours allocates nothing.
  virtual void step(double dt_s, const Vector6d& wrench_E_R) noexcept = 0;

  /// qd = 0 at the current q and time (the node's freezes). Real-time: never throws or
  /// allocates. getContactReport() then shows the contact at zero speed: the same contacts and
  /// penetration, the normal force without its damping part.
  virtual void stopMotion() noexcept = 0;

  virtual double getTime() const = 0;
  virtual const Eigen::VectorXd& getQ() const = 0;
  virtual const Eigen::VectorXd& getQd() const = 0;
  /// Pose of E in R at the current q.
  virtual const Eigen::Isometry3d& getX_RE() const = 0;
  /// Per joint, whether it touches a limit (within TwinParameters::limit_contact_tolerance).
  virtual const std::vector<LimitState>& getLimitStates() const = 0;
  /// Failed steps (see step(); the state was then held); 0 in normal operation.
  virtual std::uint64_t getNumFailedSteps() const = 0;
  /// The stable time step and the speed bound, computed at construction (calcStepBounds).
  virtual const StepBounds& getStepBounds() const = 0;
  /// Contact with the scene at the current state (docs/contact.md); all zero for an engine built
  /// without a ContactModel. Real-time: the report is filled by step(), reading it costs nothing.
  virtual const ContactReport& getContactReport() const {
    static const ContactReport kNone{};
    return kNone;
  }

  // --- Analysis at the current state (for comparison tests; may allocate). ---

  /// Joint-space inertia matrix H(q) (kg m^2, kg, kg m), n x n.
  virtual Eigen::MatrixXd calcMassMatrix() const = 0;
  /// Coriolis and centrifugal torques c(q, qd) (N m or N); gravity is off.
  virtual Eigen::VectorXd calcBiasTorques() const = 0;
  /// Geometric Jacobian of E in R at q: [v_RE; w_RE] = J qd.
  virtual Jacobian calcJacobian() const = 0;
  /// Kinetic energy 0.5 qd^T H qd (J).
  virtual double calcKineticEnergy() const = 0;
};

}  // namespace haptictwin
