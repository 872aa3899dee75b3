// A yardstick for the twin physics: the same chain, artificial inertia, joint and Cartesian
// friction and driving wrench, simulated by MuJoCo 2.2.2 (from a generated URDF). Used by the
// benchmarks to compare cost and behaviour with our engines; not part of the library.
//
// Differences from our engines that are MuJoCo's own and deliberately kept: joint limits are
// soft constraints (default solref/solimp, so a pushed joint penetrates its limit a little),
// the Euler integrator treats joint damping implicitly, and the Cartesian friction is explicit
// (computed from the velocity at the start of the step).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "haptictwin/model/robot_model.hpp"
#include "haptictwin/twin_parameters.hpp"
#include "haptictwin/types.hpp"

struct mjModel_;
struct mjData_;

namespace haptictwin {
namespace bench {

/// Generates the URDF MuJoCo reads for `model`: only the chain (base link, one link per moving
/// body, joints with origin xyz/rpy from Joint::X_PJ, axis, <limit> for revolute/prismatic,
/// continuous without limits), no geometry, each moving link's <inertial> from
/// calcArtificialInertia(model, params) (mass, COM origin, full inertia tensor ixx..izz about
/// the COM), <dynamics damping="d_joint"/>, and the block
/// <mujoco><compiler discardvisual="true" fusestatic="false"/></mujoco>. Numbers are printed
/// with 17 significant digits.
std::string makeMujocoUrdf(const RobotModel& model, const TwinParameters& params);

/// The twin in MuJoCo. Not copyable or movable (it owns the mjModel/mjData).
class MujocoTwin {
 public:
  /// Loads the generated URDF (through MuJoCo's VFS), sets gravity 0, timestep dt_s, the state
  /// q = q0 (rad or m; must be within the limits) and qd = 0, and checks the compiled model
  /// against `model` (dof count, no geoms, joint types, axes, limits, damping, mass properties,
  /// body frames). Throws std::runtime_error with MuJoCo's error text (or the mismatch found)
  /// on failure, std::invalid_argument for a dt_s that is not finite and > 0.
  MujocoTwin(const RobotModel& model, const TwinParameters& params, double dt_s,
             const Eigen::VectorXd& q0);
  ~MujocoTwin();

  MujocoTwin(const MujocoTwin&) = delete;
  MujocoTwin& operator=(const MujocoTwin&) = delete;

  /// One control cycle of dt_s with the wrench wrench_E_R = [f (N); m (N m)] at E, expressed in
  /// R (world): applies f - d_cart_p v_E and m - d_cart_theta w (v_E, w from the current state)
  /// as xfrc_applied on the last body, with the moment shifted to the body's centre of mass,
  /// then advances one MuJoCo step. Allocates nothing.
  void step(const Vector6d& wrench_E_R);

  /// Puts the twin at q (rad or m) with velocities qd (rad/s or m/s), in model order; the wrench
  /// is kept. Not for the cycle: MuJoCo recomputes the whole state (mj_forward).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  /// Joint positions (rad or m) and velocities (rad/s or m/s), one per joint of the RobotModel,
  /// in model order.
  const Eigen::VectorXd& getQ() const { return q_; }
  const Eigen::VectorXd& getQd() const { return qd_; }

  /// Pose of E in R at the current state.
  Eigen::Isometry3d calcX_RE() const;

  /// Number of joint-limit constraint rows MuJoCo has at the current state (joints beyond
  /// their limits), for reporting.
  int getNumLimitsActive() const;

 private:
  void readState();

  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  int n_ = 0;
  int end_body_ = -1;  // MuJoCo body id of the last moving body
  std::vector<int> qpos_adr_;
  std::vector<int> dof_adr_;
  Eigen::Isometry3d X_CE_ = Eigen::Isometry3d::Identity();
  double d_cart_p_ = 0.0;
  double d_cart_theta_ = 0.0;
  Eigen::VectorXd q_;
  Eigen::VectorXd qd_;
};

}  // namespace bench
}  // namespace haptictwin
