#include "haptictwin/fit/haptic_robot_ik.hpp"

#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>

#include "haptictwin/errors.hpp"
#include "haptictwin/sim/rotation_math.hpp"
#include "kdl_chain.hpp"

namespace haptictwin {

const char* toString(Reach r) {
  switch (r) {
    case Reach::kReachable:
      return "reachable";
    case Reach::kNearSingular:
      return "near_singular";
    case Reach::kJointLimits:
      return "joint_limits";
    case Reach::kOutOfReach:
      break;
  }
  return "out_of_reach";
}

struct HapticRobotIk::Kdl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
  std::unique_ptr<KDL::ChainJntToJacSolver> jacobian;
};

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr int kPolishSteps = 3;
// A chain shorter than this (m) moves no flange: its reach scales the IK's weights.
constexpr double kMinReach_m = 1e-6;
// Gauss-Newton converges quadratically from within about this of a solution (m, rad): KDL's
// solver leaves a converged start near 1e-8, one that did not converge orders of magnitude
// farther.
constexpr double kPolishFrom_m = 1e-4, kPolishFrom_rad = 1e-4;

// KDL's LM solver knows no limits: a revolute joint's solution is moved by whole turns to the one
// within its limits nearest to the seed (else nearest to the seed), a continuous joint's to the
// turn nearest to the seed.
void shiftTurns(const RobotModel& model, const Eigen::VectorXd& seed, Eigen::VectorXd& q) {
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    if (j.type == JointType::kPrismatic) continue;
    double best = q(i);
    double best_distance = std::numeric_limits<double>::infinity();
    bool best_inside = false;
    const double base = q(i) - kTwoPi * std::round((q(i) - seed(i)) / kTwoPi);
    for (int k = -2; k <= 2; ++k) {
      const double v = base + kTwoPi * k;
      const bool inside = !j.hasPositionLimits() || (v >= j.lower && v <= j.upper);
      const double d = std::abs(v - seed(i));
      if ((inside && !best_inside) || (inside == best_inside && d < best_distance)) {
        best = v;
        best_distance = d;
        best_inside = inside;
      }
    }
    q(i) = best;
  }
}

// The smallest distance of q to a limit (rad or m) and its joint.
std::pair<double, int> jointMargin(const RobotModel& model, const Eigen::VectorXd& q) {
  double margin = std::numeric_limits<double>::infinity();
  int joint = -1;
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    if (!j.hasPositionLimits()) continue;
    const double m = std::min(q(i) - j.lower, j.upper - q(i));
    if (m < margin) {
      margin = m;
      joint = i;
    }
  }
  return {margin, joint};
}

// Residuals of q against X_goal by our own FK: position (m) and rotation angle (rad).
std::pair<double, double> residuals(const RobotModel& model, const Eigen::VectorXd& q,
                                    const Eigen::Isometry3d& X_goal) {
  const Eigen::Isometry3d X = model.calcX_RE(q);
  const double dp = (X.translation() - X_goal.translation()).norm();
  return {dp, calcRotationAngle(X.linear(), X_goal.linear())};
}

double calcReach(const RobotModel& model) {
  double reach = model.getX_CE().translation().norm();
  for (int i = 0; i < model.getNumJoints(); ++i) {
    const Joint& j = model.getJoint(i);
    if (i > 0) reach += j.X_PJ.translation().norm();
    if (j.type == JointType::kPrismatic) reach += std::max(std::abs(j.lower), std::abs(j.upper));
  }
  return reach;
}

// Worse is larger: a reachable solution beats one near a singularity, which beats one beyond a
// limit.
int rank(Reach r) {
  return static_cast<int>(r);
}

}  // namespace

HapticRobotIk::HapticRobotIk(std::shared_ptr<const RobotModel> model, const IkSettings& settings)
    : model_(std::move(model)), settings_(settings), kdl_(std::make_unique<Kdl>()) {
  const IkSettings& s = settings_;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(s.tolerance_m) || !positive(s.tolerance_rad)) {
    throw ParameterError("IK tolerances must be positive and finite (m, rad)");
  }
  if (!std::isfinite(s.joint_margin) || s.joint_margin < 0.0) {
    throw ParameterError("joint_margin must be >= 0 (rad or m)");
  }
  if (std::isnan(s.max_condition_number) || s.max_condition_number < 1.0) {
    throw ParameterError("max_condition_number must be at least 1 (inf: no limit)");
  }
  if (s.starts < 1 || s.max_iterations < 1) {
    throw ParameterError("starts and max_iterations must be at least 1");
  }
  const RobotModel& m = *model_;
  for (int i = 0; i < m.getNumJoints(); ++i) {
    const Joint& j = m.getJoint(i);
    if (j.hasPositionLimits() && !(j.upper - j.lower > 2.0 * s.joint_margin)) {
      throw ParameterError("the joint margin " + std::to_string(s.joint_margin) +
                           " leaves no range of the haptic robot's joint '" + j.name + "' [" +
                           std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]");
    }
  }
  reach_m_ = calcReach(m);
  if (!(reach_m_ >= kMinReach_m)) {
    throw ParameterError("the haptic robot '" + m.getRobotName() + "' from " + m.getBaseLink() +
                         " to " + m.getTipLink() + " spans " + std::to_string(reach_m_) +
                         " m: no flange moves (give its --haptic-robot-base-link and "
                         "--haptic-robot-flange-link)");
  }
  kdl_->chain = buildKdlChain(m);
  // Rotation weighted by the reach: a radian at the flange counts as much as the reach's metre.
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1.0, 1.0, 1.0, reach_m_, reach_m_, reach_m_;
  // The LM solver's own stop (weighted error norm) well below our acceptance, so that a
  // converging start is never stopped short of it.
  const double eps = 1e-3 * std::min(s.tolerance_m, s.tolerance_rad * reach_m_);
  kdl_->ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(kdl_->chain, weights, eps,
                                                         s.max_iterations, 1e-15);
  kdl_->jacobian = std::make_unique<KDL::ChainJntToJacSolver>(kdl_->chain);
  // The fixed starts: drawn once, uniformly within the limits, the same for every pose.
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 1; k < s.starts; ++k) {
    Eigen::VectorXd q(m.getNumJoints());
    for (int i = 0; i < m.getNumJoints(); ++i) {
      const Joint& j = m.getJoint(i);
      q(i) = j.getSampleLower() + unit(rng) * (j.getSampleUpper() - j.getSampleLower());
    }
    starts_.push_back(std::move(q));
  }
}

HapticRobotIk::~HapticRobotIk() = default;

void HapticRobotIk::polish(const Eigen::Isometry3d& X_HF, Eigen::VectorXd& q) const {
  // KDL's LM solver stops near 1e-8: a few Gauss-Newton steps on our own FK's error, with KDL's
  // flange Jacobian (reference point F, axes of H), take a converged start to rounding. Steps
  // of a start that did not converge are bounded by the solver's result being checked after.
  const RobotModel& m = *model_;
  KDL::JntArray kq(static_cast<unsigned>(q.size()));
  KDL::Jacobian J(static_cast<unsigned>(q.size()));
  for (int k = 0; k < kPolishSteps; ++k) {
    const Eigen::Isometry3d X = m.calcX_RE(q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = X_HF.translation() - X.translation();
    e.tail<3>() = calcRotationVector(X_HF.linear() * X.linear().transpose());  // in H
    if (e.head<3>().norm() < 1e-15 && e.tail<3>().norm() < 1e-15) return;
    toKdlJoints(q, kq);
    kdl_->jacobian->JntToJac(kq, J);
    const Eigen::VectorXd dq = J.data.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(e);
    if (!dq.allFinite()) return;
    q += dq;
  }
}

Eigen::VectorXd HapticRobotIk::scaledSingularValues(const Eigen::VectorXd& q) const {
  KDL::JntArray kq(static_cast<unsigned>(q.size()));
  toKdlJoints(q, kq);
  KDL::Jacobian J(static_cast<unsigned>(q.size()));
  kdl_->jacobian->JntToJac(kq, J);
  Eigen::MatrixXd Js = J.data;
  Js.topRows(3) /= reach_m_;
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Js).singularValues();
}

double HapticRobotIk::conditionNumber(const Eigen::VectorXd& q) const {
  // min(6, n) singular values: a robot of fewer than six joints is judged within the motions it
  // has (the directions it lacks are the IK's to refuse, not a singularity).
  const Eigen::VectorXd sv = scaledSingularValues(q);
  if (sv.size() == 0 || !(sv(sv.size() - 1) > 0.0)) return std::numeric_limits<double>::infinity();
  return sv(0) / sv(sv.size() - 1);
}

IkSolution HapticRobotIk::solve(const Eigen::Isometry3d& X_HF,
                                const Eigen::VectorXd& q_seed) const {
  const RobotModel& m = *model_;
  const int n = m.getNumJoints();
  IkSolution best;
  if (q_seed.size() != n) {
    throw ParameterError("IK seed has " + std::to_string(q_seed.size()) + " values; the haptic " +
                         "robot '" + m.getRobotName() + "' has " + std::to_string(n) + " joints");
  }
  if (!q_seed.allFinite()) throw ParameterError("IK seed is not finite");
  if (!X_HF.matrix().allFinite()) return best;
  const Eigen::Vector3d p_J1 = m.getJoint(0).X_PJ.translation();
  // Beyond every configuration's distance: out of reach, no start needed.
  if ((X_HF.translation() - p_J1).norm() > reach_m_ + settings_.tolerance_m) return best;
  const KDL::Frame goal = toKdlFrame(X_HF);
  KDL::JntArray q_init(static_cast<unsigned>(n)), q_out(static_cast<unsigned>(n));
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= static_cast<int>(starts_.size()); ++k) {
    const Eigen::VectorXd& start = k == 0 ? q_seed : starts_[static_cast<size_t>(k - 1)];
    toKdlJoints(start, q_init);
    ++best.starts_tried;
    kdl_->ik->CartToJnt(q_init, goal, q_out);
    Eigen::VectorXd q = q_out.data;
    if (!q.allFinite()) continue;
    // A start the LM solver left far from the pose has not converged: polishing cannot help.
    const auto [dp0, dr0] = residuals(m, q, X_HF);
    if (dp0 > kPolishFrom_m || dr0 > kPolishFrom_rad) continue;
    polish(X_HF, q);
    shiftTurns(m, q_seed, q);
    const auto [dp, dr] = residuals(m, q, X_HF);
    if (dp > settings_.tolerance_m || dr > settings_.tolerance_rad) continue;
    const auto [margin, joint] = jointMargin(m, q);
    const double c = conditionNumber(q);
    const Reach reach = margin < settings_.joint_margin          ? Reach::kJointLimits
                        : !(c <= settings_.max_condition_number) ? Reach::kNearSingular
                                                                 : Reach::kReachable;
    const double distance = (q - q_seed).norm();
    const bool better =
        rank(reach) < rank(best.reach) || (reach == best.reach && distance < best_distance);
    if (better) {
      best.reach = reach;
      best.q = q;
      best.residual_m = dp;
      best.residual_rad = dr;
      best.joint_margin = margin;
      best.limiting_joint = joint;
      best.condition_number = c;
      best_distance = distance;
    }
    // The seed's own solution, when good, is the continuous one along a session: keep it.
    if (best.reach == Reach::kReachable) break;
  }
  return best;
}

}  // namespace haptictwin
