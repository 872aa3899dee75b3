// The impact sweep behind the impulse-solver choice: random Panda states with 1-4 joints exactly
// at a limit and moving into it, one step of 1e-9 s with no wrench; counts the states after which
// a stopped joint still moves into its stop. Used by test_impact_sweep and by the
// haptictwin-solver-sweep tool that produced the table in docs/simbody-engine.md.
#pragma once

#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"

namespace haptictwin::test {

struct SweepResult {
  int states = 0;
  int still_closing = 0;  ///< states where some stopped joint still moves into its stop
  double worst = 0.0;     ///< fastest such motion (rad/s)
};

SweepResult sweepImpacts(const SimbodySolverOptions& options, int states, unsigned seed);

}  // namespace haptictwin::test
