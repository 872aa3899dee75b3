#include "haptictwin/sim/simulated_operator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/sim/rotation_math.hpp"

namespace haptictwin {

void OperatorParameters::validate() const {
  auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!ok(stiffness_Npm) || !ok(stiffness_Nmprad) || !ok(damping_Nspm) || !ok(damping_Nmsprad)) {
    throw ParameterError("operator: stiffness and damping must be finite and >= 0");
  }
  if (!(max_force_N > 0.0) || !(max_moment_Nm > 0.0)) {
    throw ParameterError("operator: force and moment limits must be > 0 (or infinite)");
  }
}

OperatorTarget OperatorTarget::waypoints(std::vector<TimedPose> poses) {
  if (poses.empty()) throw std::invalid_argument("operator target: no waypoints");
  for (size_t i = 1; i < poses.size(); ++i) {
    if (!(poses[i].time_s > poses[i - 1].time_s)) {
      throw std::invalid_argument("operator target: waypoint " + std::to_string(i) +
                                  " at t = " + std::to_string(poses[i].time_s) +
                                  " s does not come after the previous one (t = " +
                                  std::to_string(poses[i - 1].time_s) + " s)");
    }
  }
  OperatorTarget t;
  t.waypoints_ = std::move(poses);
  return t;
}

OperatorTarget OperatorTarget::randomMotion(const Eigen::Isometry3d& center, double amplitude_m,
                                            double amplitude_rad, double bandwidth_hz,
                                            unsigned seed) {
  if (!(bandwidth_hz > 0.05)) throw std::invalid_argument("operator target: bandwidth <= 0.05 Hz");
  OperatorTarget t;
  t.random_ = true;
  t.center_ = center;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> freq(0.05, bandwidth_hz), phase(0.0, 2.0 * M_PI);
  for (int axis = 0; axis < 6; ++axis) {
    for (int k = 0; k < 3; ++k) {
      // Amplitudes 1/2, 1/3, 1/6 of the total, so the sum stays within the amplitude.
      const double share = k == 0 ? 0.5 : (k == 1 ? 1.0 / 3.0 : 1.0 / 6.0);
      t.amp_(axis, k) = share * (axis < 3 ? amplitude_m : amplitude_rad);
      t.omega_(axis, k) = 2.0 * M_PI * freq(rng);
      t.phase_(axis, k) = phase(rng);
    }
  }
  return t;
}

Eigen::Isometry3d OperatorTarget::calcTarget(double t) const noexcept {
  if (random_) {
    Vector6d d;
    for (int axis = 0; axis < 6; ++axis) {
      double v = 0.0;
      for (int k = 0; k < 3; ++k) {
        v += amp_(axis, k) * (std::sin(omega_(axis, k) * t + phase_(axis, k)) -
                              std::sin(phase_(axis, k)));  // zero offset at t = 0
      }
      d[axis] = v;
    }
    Eigen::Isometry3d X = center_;
    X.translation() += d.head<3>();
    X.linear() = calcRotationMatrix(d.tail<3>()) * center_.linear();
    return X;
  }
  if (t <= waypoints_.front().time_s) return waypoints_.front().X_HT;
  if (t >= waypoints_.back().time_s) return waypoints_.back().X_HT;
  // First waypoint after t (binary search: long recorded paths stay cheap per step).
  const auto it = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                   [](double time, const TimedPose& p) { return time < p.time_s; });
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double s = (t - a.time_s) / (b.time_s - a.time_s);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = (1.0 - s) * a.X_HT.translation() + s * b.X_HT.translation();
  X.linear() = Eigen::Quaterniond(a.X_HT.linear())
                   .slerp(s, Eigen::Quaterniond(b.X_HT.linear()))
                   .toRotationMatrix();
  return X;
}

SimulatedOperator::SimulatedOperator(const OperatorParameters& params, OperatorTarget target)
    : params_(params), target_(std::move(target)) {
  params_.validate();
}

Vector6d SimulatedOperator::calcWrench_F_H(double t, const Eigen::Isometry3d& X_HF,
                                           const Vector6d& velocity_F_H) const noexcept {
  Vector6d w = Vector6d::Zero();
  if (t >= params_.release_time_s) return w;
  const Eigen::Isometry3d X_HT = target_.calcTarget(t);
  const Eigen::Vector3d e_p = X_HT.translation() - X_HF.translation();
  const Eigen::Vector3d e_r = calcRotationVector(X_HT.linear() * X_HF.linear().transpose());
  Eigen::Vector3d f = params_.stiffness_Npm * e_p - params_.damping_Nspm * velocity_F_H.head<3>();
  Eigen::Vector3d m =
      params_.stiffness_Nmprad * e_r - params_.damping_Nmsprad * velocity_F_H.tail<3>();
  if (f.norm() > params_.max_force_N) f *= params_.max_force_N / f.norm();
  if (m.norm() > params_.max_moment_Nm) m *= params_.max_moment_Nm / m.norm();
  w << f, m;
  return w;
}

}  // namespace haptictwin
