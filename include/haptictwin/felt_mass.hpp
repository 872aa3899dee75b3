// The translational mass the operator feels at the handle E: the operational-space inertia
// Lambda_v = (J_v H^-1 J_v^T)^-1 (3x3, kg), with H the joint-space inertia of ALL the artificial
// masses (m_main, I_main and every m_other, I_other body; docs/twin-parameters.md) and J_v the
// translational rows of the geometric Jacobian of E in R. It is m_main only when E has full
// Cartesian freedom and the other bodies do not move; on the Panda at home it is 30.7 to 42.3 kg
// for m_main = 30 kg. Not real-time: allocates (Engine::calcMassMatrix).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include "haptictwin/engine/engine.hpp"

namespace haptictwin {

struct FeltMass {
  /// Lambda_v expressed in R (kg); rows and columns in a direction E cannot move along hold
  /// +infinity (see bounded).
  Eigen::Matrix3d Lambda_v_R = Eigen::Matrix3d::Zero();
  /// The lightest and heaviest felt mass over all push directions (kg): the eigenvalues of
  /// Lambda_v. max_kg is +infinity when J_v is singular (E cannot move along some direction).
  double min_kg = 0.0, max_kg = 0.0;
  /// What a push along x, y, z of R feels like (kg): the effective mass 1 / (u^T Lambda_v^-1 u)
  /// for u each axis, i.e. a pure force f along u over the component of E's acceleration along
  /// u (from rest). Not the diagonal of Lambda_v, which is the force needed to accelerate E along
  /// that axis alone (with sideways forces too). +infinity when E cannot move along the axis.
  Eigen::Vector3d along_R_kg = Eigen::Vector3d::Zero();
  /// False when J_v H^-1 J_v^T is singular (to rounding, kSingularRatio): some direction has no
  /// finite felt mass.
  bool bounded = true;

  /// An eigenvalue of J_v H^-1 J_v^T (1/kg) below kSingularRatio times its largest is zero to
  /// rounding: its products accumulate n relative errors of order epsilon; 1e-12 leaves three
  /// orders of margin above that for the 16 joints of a node (DeviceCommand::kMaxJoints).
  static constexpr double kSingularRatio = 1e-12;
};

/// Lambda_v from H (n x n, joint-space inertia, kg m^2 / kg / kg m) and J (6 x n, the geometric
/// Jacobian of E in R). Never NaN: a singular J_v gives +infinity where the mass is unbounded; a
/// non-finite or non-positive-definite H or a non-finite J throws std::invalid_argument.
FeltMass calcFeltMass(const Eigen::MatrixXd& H, const Jacobian& J);
/// The same at the engine's current state (calcMassMatrix, calcJacobian).
FeltMass calcFeltMass(const Engine& engine);

/// The range of felt masses over samples of a session (kg): min of the min_kg, max of the max_kg.
struct FeltMassRange {
  double min_kg = std::numeric_limits<double>::infinity();
  double max_kg = -std::numeric_limits<double>::infinity();
  std::uint64_t samples = 0;

  void add(const FeltMass& m) {
    min_kg = std::min(min_kg, m.min_kg);
    max_kg = std::max(max_kg, m.max_kg);
    ++samples;
  }
  void merge(const FeltMassRange& r) {
    min_kg = std::min(min_kg, r.min_kg);
    max_kg = std::max(max_kg, r.max_kg);
    samples += r.samples;
  }
};

}  // namespace haptictwin
