// The Simbody engine, the product engine, and its Simbody-specific settings. Generic code sees
// only the Engine interface (engine.hpp) and chooses an engine through EngineOptions
// (engine_options.hpp).
#pragma once

#include <cstdint>
#include <memory>

#include "haptictwin/engine/engine.hpp"

namespace haptictwin {

/// How the Simbody engine steps, and the settings of Simbody's impulse solver. The defaults are
/// the product's; the alternatives exist so that the choice can be re-measured
/// (tools/solver_sweep, bench/bench_engines, docs/simbody-engine.md, docs/performance.md).
struct SimbodySolverOptions {
  /// Both take one fixed step of the control cycle's dt with the same physics (semi-explicit
  /// Euler, impact then velocity-level complementarity at the joint stops, with the physics of
  /// Simbody's HardStops; only kSemiExplicitEuler puts HardStops in the system).
  enum class Stepper {
    /// Our StopStepper (default): every workspace sized once, no heap allocation per step,
    /// limits solved exactly.
    kStopStepper,
    /// Simbody's own SemiExplicitEulerTimeStepper, with the impulse solver below (allocates on
    /// every step).
    kSemiExplicitEuler,
  };
  Stepper stepper = Stepper::kStopStepper;
  /// Impulse solver of the kSemiExplicitEuler stepper.
  enum class Solver { kPgs, kPlus };
  /// PGS (projected Gauss-Seidel) by default: Simbody's PLUS default was seen to engage the
  /// wrong set of stops when several are near at once.
  Solver solver = Solver::kPgs;
  /// PGS convergence tolerance (dimensionless, on the constraint-space velocity error, m/s or
  /// rad/s) and iteration cap.
  double pgs_convergence_tol = 1e-13;
  int pgs_max_iterations = 10000;
};

/// Creates the Simbody engine (Release Simbody, joint stops as HardStopUpper/Lower, stepped as
/// `solver` says; see docs/simbody-engine.md). Starts at q = default configuration, qd = 0,
/// t = 0. With `contact` (null: free space, the system exactly as without contact) the twin's
/// shapes touch the scene through Simbody's compliant contact (docs/contact.md), the contact is
/// part of getStepBounds() and getContactReport() reports it after every step. Throws
/// ParameterError for invalid parameters, solver settings or contact parameters, ModelError for
/// an unusable collision mesh.
std::unique_ptr<Engine> makeSimbodyEngine(std::shared_ptr<const RobotModel> model,
                                          const TwinParameters& params,
                                          const SimbodySolverOptions& solver = {},
                                          std::shared_ptr<const ContactModel> contact = nullptr);

/// Nearest-point queries against obstacle meshes and spheres (ContactGeometry::findNearestPoint)
/// made so far by the calling thread's Simbody engines with contact: the cost counter of the
/// mesh-obstacle path (docs/contact.md, "Cost"). Brick queries are closed-form and not counted.
std::uint64_t getThreadContactNearestPointQueries() noexcept;

}  // namespace haptictwin
