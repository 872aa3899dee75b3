#include "stop_stepper.hpp"

#include <algorithm>
#include <utility>

#include "clamp_to_limits.hpp"

#include "haptictwin/util/invariant.hpp"

namespace haptictwin::detail {
namespace {

// Largest number of proximal stops one step can take: both sides of every limited joint, at
// most what LcpSolver solves.
int maxProximal(const std::vector<JointStops>& stops) {
  return std::min(2 * static_cast<int>(stops.size()), LcpSolver::kMaxSize);
}

}  // namespace

StopStepper::StopStepper(const SimTK::MultibodySystem& system,
                         std::vector<JointCoordinate> coordinates, std::vector<JointStops> stops,
                         double contact_tol)
    : system_(system),
      matter_(system.getMatterSubsystem()),
      coordinates_(std::move(coordinates)),
      stops_(std::move(stops)),
      contact_tol_(contact_tol),
      nu_(system.getMatterSubsystem().getNumMobilities()),
      lcp_(maxProximal(stops_)) {
  const int m_max = maxProximal(stops_);
  proximal_stop_.resize(static_cast<size_t>(m_max));
  proximal_sign_.resize(static_cast<size_t>(m_max));
  unit_.resize(nu_);
  unit_ = 0.0;
  minv_col_.resize(nu_);
  columns_.setZero(nu_, m_max);
  A_.setZero(m_max, m_max);
  v_.setZero(m_max);
  p_.setZero(m_max);
  udot_.setZero(nu_);
}

void StopStepper::prepare(SimTK::State& s) {
  system_.realize(s, SimTK::Stage::Acceleration);
  matter_.multiplyByMInv(s, unit_, minv_col_);
}

int StopStepper::collectProximal(const SimTK::State& s) {
  const int m_max = static_cast<int>(proximal_stop_.size());
  int m = 0;
  const SimTK::Vector& q = s.getQ();
  for (int k = 0; k < static_cast<int>(stops_.size()); ++k) {
    const JointStops& j = stops_[static_cast<size_t>(k)];
    // Both sides can be proximal only for a range within 2 tol; Simbody takes both then, too.
    // HardStopLower/Upper's isProximal: sign convention * (q - position) <= tol.
    const std::pair<double, double> sides[] = {{1.0, j.lower_limit}, {-1.0, j.upper_limit}};
    for (const auto& [sign, limit] : sides) {
      if (!(sign * (q[j.q] - limit) <= contact_tol_)) continue;
      if (m == m_max) return -1;
      proximal_stop_[static_cast<size_t>(m)] = k;
      proximal_sign_[static_cast<size_t>(m)] = sign;
      ++m;
    }
  }
  return m;
}

// Columns M^-1 G^T (one articulated-body solve per proximal stop) and A = G M^-1 G^T.
void StopStepper::calcContactCompliance(const SimTK::State& s) {
  for (int a = 0; a < num_proximal_; ++a) {
    const SimTK::UIndex ua = proximalU(a);
    unit_[ua] = 1.0;
    matter_.multiplyByMInv(s, unit_, minv_col_);
    unit_[ua] = 0.0;
    const double sa = proximalSign(a);
    for (int r = 0; r < nu_; ++r) columns_(r, a) = sa * minv_col_[r];
  }
  for (int a = 0; a < num_proximal_; ++a) {
    const SimTK::UIndex ua = proximalU(a);
    for (int b = 0; b < num_proximal_; ++b)
      A_(a, b) = proximalSign(a) * columns_(static_cast<int>(ua), b);
  }
}

// u += M^-1 G^T p (p in N s or N m s per stop).
void StopStepper::addContactImpulse(SimTK::State& s, const Eigen::VectorXd& p) const {
  SimTK::Vector& u = s.updU();
  for (int r = 0; r < nu_; ++r) {
    double du = 0.0;
    for (int a = 0; a < num_proximal_; ++a) du += columns_(r, a) * p[a];
    u[r] += du;
  }
}

bool StopStepper::step(SimTK::State& s, double h) {
  HAPTICTWIN_INVARIANT(s.getNU() == nu_ && unit_.size() == nu_ && minv_col_.size() == nu_ &&
                           udot_.size() == nu_ && columns_.rows() == nu_,
                       "StopStepper: the State or a workspace does not match the chain's nu");
  HAPTICTWIN_INVARIANT(columns_.cols() == static_cast<Eigen::Index>(proximal_stop_.size()) &&
                           A_.rows() == columns_.cols() && v_.size() == columns_.cols() &&
                           p_.size() == columns_.cols() &&
                           proximal_sign_.size() == proximal_stop_.size(),
                       "StopStepper: a workspace is not sized for the most proximal stops");
  system_.realize(s, SimTK::Stage::Position);
  num_proximal_ = collectProximal(s);
  if (num_proximal_ < 0) {
    num_proximal_ = static_cast<int>(proximal_stop_.size());
    return false;
  }

  if (num_proximal_ > 0) {
    calcContactCompliance(s);
    // Impact, compression phase only (no restitution), all proximal stops taking part.
    bool closing = false;
    for (int a = 0; a < num_proximal_; ++a) {
      const SimTK::UIndex ua = proximalU(a);
      v_[a] = proximalSign(a) * s.getU()[ua];
      closing = closing || v_[a] < -0.1 * contact_tol_;
    }
    if (closing) {
      if (!lcp_.solve(A_, v_.head(num_proximal_), p_.head(num_proximal_))) return false;
      addContactImpulse(s, p_);
      v_.head(num_proximal_) +=
          A_.topLeftCorner(num_proximal_, num_proximal_) * p_.head(num_proximal_);
    }
  }

  // Unconstrained accelerations M^-1 (f - c) at the (post-impact) velocities; the stops'
  // constraints are never enabled, so this is Simbody's tree forward dynamics.
  system_.realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector& udot = s.getUDot();
  for (int r = 0; r < nu_; ++r) udot_[r] = udot[r];

  if (num_proximal_ > 0) {
    // The step's constraint impulse (lambda h): end-of-step contact velocities >= 0,
    // complementary to the impulses.
    for (int a = 0; a < num_proximal_; ++a) {
      const SimTK::UIndex ua = proximalU(a);
      v_[a] += h * proximalSign(a) * udot_[static_cast<int>(ua)];
    }
    if (!lcp_.solve(A_, v_.head(num_proximal_), p_.head(num_proximal_))) return false;
  }

  // q first: its invalidation (back to Time) covers u's, which then costs nothing; u first
  // would pop every subsystem's cache twice (about 1400 instructions per cycle on the Panda).
  SimTK::Vector& q = s.updQ();
  SimTK::Vector& u = s.updU();
  for (int r = 0; r < nu_; ++r) u[r] += h * udot_[r];
  if (num_proximal_ > 0) addContactImpulse(s, p_);

  // Semi-explicit Euler: positions with the new velocities (Pin/Slider: qdot = u).
  for (const JointCoordinate& c : coordinates_) q[c.q] += h * u[c.u];
  for (const JointStops& j : stops_) q[j.q] = clampToLimits(q[j.q], j.lower_limit, j.upper_limit);
  system_.realize(s, SimTK::Stage::Position);
  return true;
}

}  // namespace haptictwin::detail
