// The twin's forces besides the limits as the system's only force subsystem: viscous joint
// friction (eq. 9), isotropic Cartesian friction at E (eq. 10-11, as a force and torque on the
// end body, which is exactly J^T D J qd) and the driving wrench at E (eq. 7, as a force at E and
// a torque).
//
// Why not a Force::Custom in a GeneralForceSubsystem: per Dynamics realization that subsystem
// runs its forces through a ParallelExecutor task that zeroes thread-local force arrays, lets the
// force add into them and then adds them into the system's arrays: about 2400 instructions per
// cycle on the Panda besides the 1400 of the force itself (callgrind, docs/performance.md). Here
// the force adds straight into the system's Dynamics-stage arrays. Those start at zero (nothing
// applies forces at an earlier stage), so every entry is the same double as before: 0 + x == x.
#pragma once

#include <Simbody.h>

#include <utility>
#include <vector>

#include "haptictwin/twin_parameters.hpp"

namespace haptictwin::detail {

class TwinForceSubsystem : public SimTK::ForceSubsystem {
 public:
  /// Adds itself to `system` (which owns it); `bodies` base to tip, p_CE in m in the end body.
  TwinForceSubsystem(SimTK::MultibodySystem& system, std::vector<SimTK::MobilizedBody> bodies,
                     const SimTK::Vec3& p_CE, const TwinParameters& params) {
    adoptSubsystemGuts(new Rep(std::move(bodies), p_CE, params));
    system.addForceSubsystem(*this);
  }

  /// The driving wrench at E in R, [f (N); m (N m)], for the next Dynamics realization.
  void setWrench_E_R(const SimTK::Vec3& f, const SimTK::Vec3& m) {
    static_cast<Rep&>(updRep()).setWrench_E_R(f, m);
  }

 private:
  class Rep final : public SimTK::ForceSubsystem::Guts {
   public:
    Rep(std::vector<SimTK::MobilizedBody> bodies, const SimTK::Vec3& p_CE,
        const TwinParameters& params)
        : SimTK::ForceSubsystem::Guts("haptictwin forces", "1"),
          bodies_(std::move(bodies)),
          p_CE_(p_CE),
          d_joint_(params.d_joint),
          d_p_(params.d_cart_p_Nspm),
          d_theta_(params.d_cart_theta_Nmsprad) {}

    void setWrench_E_R(const SimTK::Vec3& f, const SimTK::Vec3& m) {
      f_E_R_ = f;
      m_E_R_ = m;
    }

    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

   private:
    Rep* cloneImpl() const override { return new Rep(*this); }

    int realizeSubsystemDynamicsImpl(const SimTK::State& s) const override {
      const SimTK::MultibodySystem& mbs = getMultibodySystem();
      SimTK::Vector& mobility = mbs.updMobilityForces(s, SimTK::Stage::Dynamics);
      SimTK::Vector_<SimTK::SpatialVec>& body = mbs.updRigidBodyForces(s, SimTK::Stage::Dynamics);
      for (const SimTK::MobilizedBody& b : bodies_) {
        b.applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), -d_joint_ * b.getOneU(s, 0),
                                mobility);
      }
      const SimTK::MobilizedBody& end = bodies_.back();
      const SimTK::Vec3 v_RE = end.findStationVelocityInGround(s, p_CE_);
      const SimTK::Vec3 w_RE = end.getBodyAngularVelocity(s);
      end.applyForceToBodyPoint(s, p_CE_, f_E_R_ - d_p_ * v_RE, body);
      end.applyBodyTorque(s, m_E_R_ - d_theta_ * w_RE, body);
      return 0;
    }

    std::vector<SimTK::MobilizedBody> bodies_;
    SimTK::Vec3 p_CE_;
    double d_joint_, d_p_, d_theta_;  // N m s/rad or N s/m; N s/m; N m s/rad
    SimTK::Vec3 f_E_R_{0, 0, 0};      // N
    SimTK::Vec3 m_E_R_{0, 0, 0};      // N m
  };
};

}  // namespace haptictwin::detail
