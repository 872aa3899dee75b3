// The twin's contact with its scene inside the Simbody engine (docs/contact.md, "The model"):
// every twin shape a ContactGeometry::TriangleMesh on its MobilizedBody, the obstacles on Ground
// (box: Brick, sphere: Sphere, cylinder and mesh: TriangleMesh), a ContactTrackerSubsystem with
// our tracker adopted for the twin against each obstacle type, and a CompliantContactSubsystem
// whose force generator produces the forces in the Dynamics stage, so the StopStepper integrates
// them.
//
// Simbody 3.7's ContactGeometry::Brick does not implement findNearestPoint() (it asserts), and its
// mesh-mesh elastic foundation is too stiff (finding 9 of changes-B.md). So our generator for
// TriangleMeshContact (TwinElasticFoundation, contact_system.cpp) evaluates the law itself for
// every twin-vs-obstacle contact: springs on the twin's faces whose centroid is inside the
// obstacle, each against the obstacle's exact nearest point, with the damping and friction capped
// for the explicit step ("Stable by construction"). Twin vs twin (self-collision) stays Simbody's
// (tracker and ElasticFoundation) unchanged.
#pragma once

#include <Simbody.h>

#include <memory>
#include <vector>

#include "haptictwin/contact/contact_model.hpp"

namespace haptictwin::detail {

class TwinElasticFoundation;

class ContactSystem {
 public:
  /// Adds the tracker and the contact force subsystems to `system` and the surfaces to Ground
  /// and `bodies` (base to tip, body i of the model). Before system.realizeTopology(). Throws
  /// ModelError naming the shape (CollisionShape::where) when a shape's mesh is not usable.
  ContactSystem(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
                std::vector<SimTK::MobilizedBody>& bodies,
                std::shared_ptr<const ContactModel> model);

  /// The contact at `s` (realized through Position; this realizes Velocity, so the contact
  /// forces Simbody computes here are cached for the next Dynamics realization at the same q
  /// and u): count, deepest spring, total normal force, bodies in contact. No heap allocation
  /// of ours (Simbody's tracker allocates its snapshot: docs/contact.md, "Cost").
  /// `at_rest` (stopMotion: u = 0 at a q whose contacts are already tracked): neither realizes
  /// Velocity nor asks Simbody for forces (both allocate); the springs are evaluated by our loop
  /// at zero speed, so the normal force is the elastic part k A d, exactly what the next step
  /// starts from.
  void report(const SimTK::State& s, ContactReport& result, bool at_rest = false) const;

  const ContactModel& getModel() const { return *model_; }

  /// The per-body effective masses (kg, base to tip; StepBounds::contact_body_mass_kg) against
  /// which our force generator caps its damping and friction slope. Not real-time.
  void setBodyMasses(const std::vector<double>& mass_kg);

  /// The step (s) the caps are computed for. Returns true when it changed: the caller must then
  /// invalidate the State's Velocity stage, so that the contact forces cached there are
  /// recomputed with it. No allocation.
  bool setStepSize(double dt_s) noexcept;

  /// What our force generator needs at run time; owned here, read through a pointer.
  struct Budget {
    std::vector<int> body_of_mobod;  ///< our body number (-1 Ground, 0..n-1) per MobilizedBodyIndex
    std::vector<double> mass_kg;     ///< effective mass per body (kg); empty: no caps
    double dt_s = 0.0;               ///< the step (s); 0: no caps
  };

 private:
  std::shared_ptr<const ContactModel> model_;
  const SimTK::MultibodySystem& system_;
  SimTK::ContactTrackerSubsystem tracker_;
  SimTK::CompliantContactSubsystem contact_;
  Budget budget_;
  const TwinElasticFoundation* generator_ = nullptr;  // owned by contact_
};

}  // namespace haptictwin::detail
