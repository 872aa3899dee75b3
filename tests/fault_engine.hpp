// A test double: a real engine whose next steps can be made to fail. It passes an absurd but
// finite wrench (kFailingWrench, within Engine::step's contract, which the invariant checks
// enforce) to the real engine; the speeds it gives are far beyond the plausibility bound, so the
// failure goes through that engine's own step guard, reached through a Twin or a node as in a
// real run. Its contact report can be set too (the views' tests: a body "in contact" without a
// scene).
#pragma once

#include <memory>

#include "haptictwin/contact/contact_model.hpp"
#include "haptictwin/engine/engine.hpp"

namespace haptictwin::test {

class FaultEngine final : public Engine {
 public:
  explicit FaultEngine(std::unique_ptr<Engine> inner) : inner_(std::move(inner)) {}

  /// Each component (N or N m): the step's speeds overflow or exceed StepBounds::max_speed.
  static constexpr double kFailingWrench = 1e200;

  /// The next `steps` steps get the failing wrench.
  void failNextSteps(int steps) { fail_ = steps; }

  /// From now on getContactReport() returns `report` (the inner engine's is ignored).
  void setContactReport(const ContactReport& report) {
    report_ = report;
    report_set_ = true;
  }
  const ContactReport& getContactReport() const override {
    return report_set_ ? report_ : inner_->getContactReport();
  }

  void step(double dt_s, const Vector6d& wrench_E_R) noexcept override {
    if (fail_ > 0) {
      --fail_;
      inner_->step(dt_s, Vector6d::Constant(kFailingWrench));
    } else {
      inner_->step(dt_s, wrench_E_R);
    }
  }

  const char* getName() const override { return inner_->getName(); }
  const RobotModel& getModel() const override { return inner_->getModel(); }
  const TwinParameters& getParameters() const override { return inner_->getParameters(); }
  void setState(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override {
    inner_->setState(t, q, qd);
  }
  void stopMotion() noexcept override { inner_->stopMotion(); }
  double getTime() const override { return inner_->getTime(); }
  const Eigen::VectorXd& getQ() const override { return inner_->getQ(); }
  const Eigen::VectorXd& getQd() const override { return inner_->getQd(); }
  const Eigen::Isometry3d& getX_RE() const override { return inner_->getX_RE(); }
  const std::vector<LimitState>& getLimitStates() const override {
    return inner_->getLimitStates();
  }
  std::uint64_t getNumFailedSteps() const override { return inner_->getNumFailedSteps(); }
  const StepBounds& getStepBounds() const override { return inner_->getStepBounds(); }
  Eigen::MatrixXd calcMassMatrix() const override { return inner_->calcMassMatrix(); }
  Eigen::VectorXd calcBiasTorques() const override { return inner_->calcBiasTorques(); }
  Jacobian calcJacobian() const override { return inner_->calcJacobian(); }
  double calcKineticEnergy() const override { return inner_->calcKineticEnergy(); }

 private:
  std::unique_ptr<Engine> inner_;
  int fail_ = 0;
  ContactReport report_;
  bool report_set_ = false;
};

}  // namespace haptictwin::test
