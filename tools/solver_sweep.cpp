// haptictwin-solver-sweep: re-measures the impulse-solver choice of docs/simbody-engine.md.
// For PLUS and for PGS at several tolerances and iteration caps, counts the random multi-stop
// Panda impacts (tests/impact_sweep.cpp) after which a joint still moves into its stop, with
// Simbody's stepper; last, the product default (our StopStepper, exact LCP).
#include <cstdio>
#include <cstdlib>

#include "impact_sweep.hpp"

int main(int argc, char** argv) {
  using haptictwin::SimbodySolverOptions;
  const int states = argc > 1 ? std::atoi(argv[1]) : 4000;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 2024u;
  std::printf("%-6s %-9s %-9s %-14s %s\n", "solver", "tol", "max_iter", "still_closing",
              "worst (rad/s)");
  SimbodySolverOptions plus;
  plus.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
  plus.solver = SimbodySolverOptions::Solver::kPlus;
  auto r = haptictwin::test::sweepImpacts(plus, states, seed);
  std::printf("%-6s %-9s %-9s %5d / %-6d %.3g\n", "PLUS", "-", "-", r.still_closing, r.states,
              r.worst);
  for (double tol : {1e-6, 1e-10, 1e-13}) {
    for (int iters : {100, 1000, 10000}) {
      SimbodySolverOptions o;
      o.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
      o.pgs_convergence_tol = tol;
      o.pgs_max_iterations = iters;
      r = haptictwin::test::sweepImpacts(o, states, seed);
      std::printf("%-6s %-9.0e %-9d %5d / %-6d %.3g\n", "PGS", tol, iters, r.still_closing,
                  r.states, r.worst);
    }
  }
  r = haptictwin::test::sweepImpacts(SimbodySolverOptions{}, states, seed);
  std::printf("%-6s %-9s %-9s %5d / %-6d %.3g\n", "exact", "-", "-", r.still_closing, r.states,
              r.worst);
  return 0;
}
