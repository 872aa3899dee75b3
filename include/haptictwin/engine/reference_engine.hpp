// The reference engine: the paper's Algorithm 1 on KDL, an independent check of the Simbody
// engine (docs/validation.md).
#pragma once

#include <memory>

#include "haptictwin/engine/engine.hpp"

namespace haptictwin {

/// Creates the reference engine: CRBA, RNE, Jacobian and FK from KDL, joint limits as exact
/// complementarity problems (impact, then constraint torques), RK4 integration and clamping.
/// Starts at q = default configuration, qd = 0, t = 0. Throws ParameterError for invalid
/// parameters or more than LcpSolver::kMaxSize limited joints.
std::unique_ptr<Engine> makeReferenceEngine(std::shared_ptr<const RobotModel> model,
                                            const TwinParameters& params);

}  // namespace haptictwin
