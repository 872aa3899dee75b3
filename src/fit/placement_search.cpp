#include "haptictwin/fit/placement_search.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/sim/rotation_math.hpp"

namespace haptictwin {
namespace {

void checkRange(const char* what, const double r[2]) {
  if (!std::isfinite(r[0]) || !std::isfinite(r[1]) || r[0] > r[1]) {
    throw ParameterError(std::string("search bounds of ") + what + ": [" + std::to_string(r[0]) +
                         ", " + std::to_string(r[1]) + "] is not a finite range, lower first");
  }
}

void checkBounds(const SearchBounds& b) {
  checkRange("x", b.x_m);
  checkRange("y", b.y_m);
  checkRange("z", b.z_m);
  checkRange("yaw", b.yaw_rad);
  if (b.scales.empty() || b.scales.size() > kMaxSearchScales) {
    throw ParameterError("the search takes 1 to " + std::to_string(kMaxSearchScales) +
                         " scales, not " + std::to_string(b.scales.size()));
  }
  for (double s : b.scales) {
    if (!std::isfinite(s) || s <= 0.0) {
      throw ParameterError("search scale " + std::to_string(s) + " is not positive");
    }
  }
  if (!(b.resolution_m > 0.0) || !(b.resolution_rad > 0.0) || !std::isfinite(b.resolution_m) ||
      !std::isfinite(b.resolution_rad)) {
    throw ParameterError("the search's resolutions must be positive (m, rad)");
  }
}

double clampTo(double v, const double r[2]) {
  return std::min(r[1], std::max(r[0], v));
}

// Compass search on the four coordinates: from `start`, try +-step on each, move to the best
// strict improvement, halve the steps when none improves, stop below the resolutions.
struct Compass {
  const SearchBounds& b;
  const std::function<double(const Placement&, double at_least)>& coverage;
  std::size_t evaluations = 0;

  // From p (in the bounds).
  std::pair<Placement, double> run(Placement p) {
    double best = evaluate(p, 0.0);
    double step[4] = {0.25 * (b.x_m[1] - b.x_m[0]), 0.25 * (b.y_m[1] - b.y_m[0]),
                      0.25 * (b.z_m[1] - b.z_m[0]), 0.25 * (b.yaw_rad[1] - b.yaw_rad[0])};
    const double resolution[4] = {b.resolution_m, b.resolution_m, b.resolution_m, b.resolution_rad};
    const double* range[4] = {b.x_m, b.y_m, b.z_m, b.yaw_rad};
    for (;;) {
      bool refining = false;
      for (int d = 0; d < 4; ++d) refining = refining || step[d] >= resolution[d];
      if (!refining || best >= 1.0 || evaluations >= kMaxEvaluationsPerScale) break;
      Placement best_p = p;
      double improved = best;
      for (int d = 0; d < 4; ++d) {
        if (step[d] < resolution[d]) continue;
        for (double sign : {1.0, -1.0}) {
          Placement c = p;
          double* v[4] = {&c.x, &c.y, &c.z, &c.yaw};
          *v[d] = clampTo(*v[d] + sign * step[d], range[d]);
          const double* now[4] = {&p.x, &p.y, &p.z, &p.yaw};
          if (*v[d] == *now[d]) continue;
          if (evaluations >= kMaxEvaluationsPerScale) break;
          // Only a strict improvement counts: stop counting a candidate that cannot make it.
          const double cv = evaluate(c, std::nextafter(improved, 2.0));
          if (cv > improved) {
            improved = cv;
            best_p = c;
          }
        }
      }
      if (improved > best) {
        best = improved;
        p = best_p;
      } else {
        for (double& s : step) s *= 0.5;
      }
    }
    return {p, best};
  }

  double evaluate(const Placement& p, double at_least) {
    ++evaluations;
    return coverage(p, at_least);
  }
};

}  // namespace

double yawOf(const Eigen::Isometry3d& X) {
  return calcRollPitchYaw(X.linear()).z();
}

Eigen::Isometry3d placementPose(const Placement& p, const Eigen::Isometry3d& start) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << p.x, p.y, p.z;
  // R = Rz(yaw) Ry(pitch) Rx(roll): turning the start by (yaw - its yaw) about z keeps the rest.
  X.linear() =
      Eigen::AngleAxisd(p.yaw - yawOf(start), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      start.linear();
  return X;
}

std::vector<PlacementCandidate> searchPlacement(const ModelAtScale& pr_at, const IkWorkers& ik,
                                                const Eigen::Isometry3d& X_HR_start,
                                                const Eigen::Isometry3d& X_EF,
                                                const std::vector<Eigen::VectorXd>& unit_samples,
                                                const Eigen::VectorXd& q_HR_home,
                                                const SearchBounds& bounds) {
  checkBounds(bounds);
  std::vector<PlacementCandidate> out;
  for (double scale : bounds.scales) {
    const std::shared_ptr<const RobotModel> pr = pr_at(scale);
    std::vector<Eigen::VectorXd> q;
    q.reserve(unit_samples.size());
    for (const Eigen::VectorXd& u : unit_samples) q.push_back(unitToConfiguration(*pr, u));
    const std::function<double(const Placement&, double)> coverage = [&](const Placement& p,
                                                                         double at_least) {
      FitPlacement fp;
      fp.X_HR = placementPose(p, X_HR_start);
      fp.X_EF = X_EF;
      return coverageAtLeast(*pr, ik, fp, q, q_HR_home, at_least);
    };
    Compass compass{bounds, coverage};
    const auto clamped = [&](Placement p) {
      p.x = clampTo(p.x, bounds.x_m);
      p.y = clampTo(p.y, bounds.y_m);
      p.z = clampTo(p.z, bounds.z_m);
      p.yaw = clampTo(p.yaw, bounds.yaw_rad);
      return p;
    };
    // The starts: the given placement, the bounds' centre, the previous scale's best; each once.
    std::vector<Placement> starts = {
        clamped({X_HR_start.translation().x(), X_HR_start.translation().y(),
                 X_HR_start.translation().z(), yawOf(X_HR_start)}),
        clamped({0.5 * (bounds.x_m[0] + bounds.x_m[1]), 0.5 * (bounds.y_m[0] + bounds.y_m[1]),
                 0.5 * (bounds.z_m[0] + bounds.z_m[1]),
                 0.5 * (bounds.yaw_rad[0] + bounds.yaw_rad[1])})};
    if (!out.empty()) starts.push_back(out.back().placement);
    PlacementCandidate c;
    c.scale = scale;
    bool found = false;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const Placement& s = starts[k];
      bool repeated = false;
      for (std::size_t i = 0; i < k; ++i) {
        const Placement& t = starts[i];
        repeated = repeated || (t.x == s.x && t.y == s.y && t.z == s.z && t.yaw == s.yaw);
      }
      if (repeated) continue;
      const auto [p, cov] = compass.run(s);
      if (!found || cov > c.coverage) {
        c.placement = p;
        c.coverage = cov;
        found = true;
      }
    }
    c.evaluations = compass.evaluations;
    c.X_HR = placementPose(c.placement, X_HR_start);
    out.push_back(c);
  }
  return out;
}

}  // namespace haptictwin
