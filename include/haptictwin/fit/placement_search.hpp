// Where to put the twin, and how large: for each scale, the X_HR translation and yaw (within
// bounds) that maximise the coverage of the PR's sampled workspace, found by compass search
// (docs/fit.md, "Search"). Roll and pitch of X_HR stay as given.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "haptictwin/fit/workspace_fit.hpp"

namespace haptictwin {

/// Most scales one search takes, and most coverage evaluations per scale (each one IK per
/// sample): the bounds keep a search's time proportional to what was asked.
inline constexpr std::size_t kMaxSearchScales = 64;
inline constexpr std::size_t kMaxEvaluationsPerScale = 2000;

struct SearchBounds {
  double x_m[2] = {0.0, 0.0}, y_m[2] = {0.0, 0.0}, z_m[2] = {0.0, 0.0};  ///< of X_HR in H (m)
  double yaw_rad[2] = {0.0, 0.0};  ///< of X_HR about H's z (rad)
  std::vector<double> scales;      ///< dimensionless, > 0
  double resolution_m = 0.01;      ///< the search stops refining a translation below this (m)
  double resolution_rad = 0.02;    ///< ... and the yaw below this (rad)
};

/// X_HR's placement: translation (m) and yaw (rad); roll and pitch are the start's.
struct Placement {
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
};

struct PlacementCandidate {
  double scale = 1.0;
  Placement placement;
  Eigen::Isometry3d X_HR = Eigen::Isometry3d::Identity();
  double coverage = 0.0;        ///< of the search's samples
  std::size_t evaluations = 0;  ///< coverage evaluations spent at this scale
};

/// The PR at a scale (a fresh load: scale multiplies every translation and prismatic limit).
using ModelAtScale = std::function<std::shared_ptr<const RobotModel>(double scale)>;

/// For each of bounds.scales, the best placement found by compass searches from the start's
/// translation and yaw (clamped into the bounds), from the bounds' centre and from the previous
/// scale's best (each distinct start once). `unit_samples` (sampleUnitCube) are
/// the same configurations at every scale. Throws ParameterError for empty or inverted bounds,
/// a non-positive scale or resolution, more than kMaxSearchScales scales.
std::vector<PlacementCandidate> searchPlacement(const ModelAtScale& pr_at, const IkWorkers& ik,
                                                const Eigen::Isometry3d& X_HR_start,
                                                const Eigen::Isometry3d& X_EF,
                                                const std::vector<Eigen::VectorXd>& unit_samples,
                                                const Eigen::VectorXd& q_HR_home,
                                                const SearchBounds& bounds);

/// X_HR with the placement's translation and yaw, and the roll and pitch of `start`.
Eigen::Isometry3d placementPose(const Placement& p, const Eigen::Isometry3d& start);

/// The yaw (rad) of `X` about its parent's z (ZYX Euler angles, as --X_HR is written).
double yawOf(const Eigen::Isometry3d& X);

}  // namespace haptictwin
