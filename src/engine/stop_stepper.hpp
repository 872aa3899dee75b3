// StopStepper, our fixed-step stepper for a Simbody chain with joint stops (the physics of
// HardStop limits; no HardStops in the system): the same physics as
// SimTK::SemiExplicitEulerTimeStepper with NoRestitution, Simultaneous induced impacts and
// NoPositionProjection (docs/simbody-engine.md), without its heap allocations.
//
// Why not the stepper itself: it allocates on every step (Vector temporaries, deep copies,
// enabling and disabling the stops' constraints re-realizes Instance and reassigns multipliers;
// Simbody's impulse solvers allocate their own work arrays). Here everything is sized once:
//  - Simbody realizes the chain (Position, Velocity, Acceleration: forces, the articulated-body
//    forward dynamics) and applies M^-1 (multiplyByMInv) into preallocated Vectors;
//  - a stop is proximal by HardStopLower/Upper's test (UnilateralContact::isProximal at the
//    constraint tolerance: s (q - limit) <= tol, s = +1 lower, -1 upper), taken here: the system
//    holds no HardStops, whose constraints Simbody would loop over in every stage although they
//    are never enabled. For a stop on a one-dof mobilizer the constraint row G is the unit row
//    of its u, so G M^-1 G^T is read off the columns of M^-1 at the proximal joints;
//  - the velocity-level complementarity problems (impact, then the step's constraint impulse)
//    are solved exactly by LcpSolver, the reference engine's allocation-free solver.
// Per step of length h, with the proximal stops P (sign s = +1 lower, -1 upper), G their
// constraint rows and A = G M^-1 G^T:
//   1. v0 = s u_P; if a stop closes (v0 < -0.1 tol):
//      impact p >= 0 _|_ A p + v0 >= 0, u += M^-1 G^T p, v0 += A p
//   2. udot = M^-1 (f - c) (unconstrained), b = v0 + h s udot_P
//   3. impulse p >= 0 _|_ A p + b >= 0; u += h udot + M^-1 G^T p; q += h u (semi-explicit Euler)
//   4. q clamped into [lower, upper]
// Pin and Slider mobilizers only (one q per u, qdot = u).
#pragma once

#include <Simbody.h>

#include <Eigen/Core>
#include <vector>

#include "haptictwin/engine/lcp_solver.hpp"

namespace haptictwin::detail {

/// One joint's coordinate and speed in the State.
struct JointCoordinate {
  SimTK::QIndex q;
  SimTK::UIndex u;
};

/// One limited joint: its coordinate and speed in the State and its two stops.
struct JointStops {
  SimTK::QIndex q;
  SimTK::UIndex u;
  double lower_limit = 0.0, upper_limit = 0.0;  // rad or m, the stops' positions
};

class StopStepper {
 public:
  /// `coordinates`: every joint of the chain (each a Pin or Slider); `stops`: the limited ones;
  /// `contact_tol` (rad or m): the distance within which a stop is proximal (Simbody's
  /// constraint tolerance). Sizes all workspaces. Not real-time.
  StopStepper(const SimTK::MultibodySystem& system, std::vector<JointCoordinate> coordinates,
              std::vector<JointStops> stops, double contact_tol);

  /// Advances `s` by h seconds (time is not touched: the forces do not depend on it), clamps q
  /// into the limits (paper Algorithm 1, line 14) and leaves Position realized, so a clamp
  /// costs no second realization. Returns false, with s unspecified, when a complementarity
  /// problem has no solution (more proximal stops than LcpSolver::kMaxSize, or an ill-posed A).
  /// Never allocates; may throw only what Simbody's realize throws.
  bool step(SimTK::State& s, double h);

  /// Realizes `s` through Acceleration and applies M^-1 once, so that Simbody allocates its
  /// lazily created cache entries here and not in the first step. Not real-time.
  void prepare(SimTK::State& s);

  /// Proximal stops in the last step (0 in free motion).
  int getNumProximal() const { return num_proximal_; }

 private:
  int collectProximal(const SimTK::State& s);
  void calcContactCompliance(const SimTK::State& s);
  void addContactImpulse(SimTK::State& s, const Eigen::VectorXd& p) const;
  // The speed index and the sign of proximal stop a (0 <= a < num_proximal_).
  SimTK::UIndex proximalU(int a) const {
    return stops_[static_cast<size_t>(proximal_stop_[static_cast<size_t>(a)])].u;
  }
  double proximalSign(int a) const { return proximal_sign_[static_cast<size_t>(a)]; }

  const SimTK::MultibodySystem& system_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<JointCoordinate> coordinates_;
  std::vector<JointStops> stops_;
  double contact_tol_;  // rad or m
  int nu_;

  // The proximal stops of this step, the first num_proximal_ entries: which entry of stops_,
  // and the sign (+1 lower, -1 upper).
  std::vector<int> proximal_stop_;
  std::vector<double> proximal_sign_;
  int num_proximal_ = 0;

  SimTK::Vector unit_;       // e_u, nu
  SimTK::Vector minv_col_;   // M^-1 e_u, nu
  Eigen::MatrixXd columns_;  // nu x m_max: M^-1 G^T (signed columns); m_max = proximal_stop_.size()
  Eigen::MatrixXd A_;        // m_max x m_max: G M^-1 G^T
  Eigen::VectorXd v_, p_;    // contact velocities (m/s or rad/s) and impulses (N s or N m s)
  Eigen::VectorXd udot_;     // unconstrained accelerations, nu
  LcpSolver lcp_;
};

}  // namespace haptictwin::detail
