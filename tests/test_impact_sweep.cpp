// Evidence for the impulse-solver choice (docs/simbody-engine.md): with Simbody's stepper and our
// PGS settings, and with our StopStepper (exact complementarity), no random multi-stop
// impact leaves a joint moving into its stop. Simbody's default PLUS solver is run on the same
// 4000 states and its count printed beside.
#include <gtest/gtest.h>

#include <iostream>

#include "impact_sweep.hpp"

namespace haptictwin {
namespace {

TEST(ImpactSweep, PgsLeavesNoJointMovingIntoItsStop) {
  SimbodySolverOptions plus;
  plus.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
  plus.solver = SimbodySolverOptions::Solver::kPlus;
  const test::SweepResult p = test::sweepImpacts(plus, 4000, 2024);
  std::cout << "[ sweep    ] PLUS: " << p.still_closing << " of " << p.states
            << " states end with a joint moving into its stop (worst " << p.worst << " rad/s)\n";
  SimbodySolverOptions pgs;
  pgs.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
  const test::SweepResult g = test::sweepImpacts(pgs, 4000, 2024);
  std::cout << "[ sweep    ] PGS (defaults): " << g.still_closing << " of " << g.states
            << " (worst " << g.worst << " rad/s)\n";
  EXPECT_EQ(g.still_closing, 0) << "worst " << g.worst << " rad/s";
}

TEST(ImpactSweep, StopStepperLeavesNoJointMovingIntoItsStop) {
  const test::SweepResult r = test::sweepImpacts(SimbodySolverOptions{}, 4000, 2024);
  std::cout << "[ sweep    ] StopStepper (exact LCP): " << r.still_closing << " of " << r.states
            << " (worst " << r.worst << " rad/s)\n";
  EXPECT_EQ(r.still_closing, 0) << "worst " << r.worst << " rad/s";
}

}  // namespace
}  // namespace haptictwin
