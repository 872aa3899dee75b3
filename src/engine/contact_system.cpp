#include "contact_system.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "simbody_conversions.hpp"

#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/errors.hpp"

namespace haptictwin {
namespace {
thread_local std::uint64_t t_nearest_point_queries = 0;
}  // namespace

std::uint64_t getThreadContactNearestPointQueries() noexcept {
  return t_nearest_point_queries;
}

namespace detail {
namespace {

using SimTK::ContactGeometry;
using SimTK::Real;
using SimTK::Transform;
using SimTK::Vec3;

// Every surface's material: 2 k with thickness 1 m on both sides of a pair gives, by Simbody's
// series combination for the elastic foundation (CompliantContactSubsystem.cpp: kh = kh1 s1 with
// s1 = kh2 / (kh1 + kh2)), exactly k per pair; c, mu combine to themselves (c1 s1 + c2 s2 and
// 2 mu1 mu2 / (mu1 + mu2) of equal values).
constexpr Real kThickness_m = 1.0;

SimTK::ContactMaterial materialOf(const ContactParameters& p) {
  return SimTK::ContactMaterial(2.0 * p.stiffness_Npm3, p.dissipation_spm, p.mu_static,
                                p.mu_dynamic, p.mu_viscous_spm);
}

ContactGeometry::TriangleMesh toTriangleMesh(const CollisionShape& shape) {
  SimTK::Array_<Vec3> vertices;
  SimTK::Array_<int> faces;
  vertices.reserve(static_cast<unsigned>(shape.mesh.vertices.size()));
  for (const Eigen::Vector3d& v : shape.mesh.vertices) vertices.push_back(toVec3(v));
  for (const std::array<int, 3>& f : shape.mesh.faces) {
    for (const int i : f) {
      if (i < 0 || i >= static_cast<int>(vertices.size())) {
        throw ModelError(shape.where + ": collision mesh of link '" + shape.link +
                         "' has a face with vertex index " + std::to_string(i) + " (it has " +
                         std::to_string(vertices.size()) + " vertices)");
      }
      faces.push_back(i);
    }
  }
  if (faces.empty()) {
    throw ModelError(shape.where + ": collision mesh of link '" + shape.link + "' has no faces");
  }
  try {
    return ContactGeometry::TriangleMesh(vertices, faces);
  } catch (const std::exception& e) {
    throw ModelError(shape.where + ": collision mesh of link '" + shape.link +
                     "' is not a closed, consistently oriented surface (Simbody: " + e.what() +
                     ")");
  }
}

// Nearest point on the surface of the box |x_i| <= h_i (box frame), and whether p is strictly
// inside. For an inside point the nearest surface point lies on the nearest face: exact for a box.
Vec3 nearestOnBox(const Vec3& h, const Vec3& p, bool& inside) {
  Vec3 c = p;
  inside = true;
  for (int i = 0; i < 3; ++i) {
    if (c[i] <= -h[i]) {
      c[i] = -h[i];
      inside = false;
    } else if (c[i] >= h[i]) {
      c[i] = h[i];
      inside = false;
    }
  }
  if (inside) {
    int axis = 0;
    Real depth = h[0] - std::abs(c[0]);
    for (int i = 1; i < 3; ++i) {
      const Real d = h[i] - std::abs(c[i]);
      if (d < depth) {
        depth = d;
        axis = i;
      }
    }
    c[axis] = c[axis] < 0 ? -h[axis] : h[axis];
  }
  return c;
}

// The nearest point of `other` (its own frame) to p, exactly as the elastic foundation uses it;
// a Brick is answered by nearestOnBox (Simbody 3.7's Brick::findNearestPoint is unimplemented).
// A TriangleMesh answers through its OBB tree, `inside` by the nearest face's normal
// (ContactGeometry_TriangleMesh.cpp): exact on a flat face, and on a convex mesh everywhere.
Vec3 nearestOn(const ContactGeometry& other, const Vec3& p, bool& inside) {
  if (other.getTypeId() == ContactGeometry::Brick::classTypeId()) {
    return nearestOnBox(ContactGeometry::Brick::getAs(other).getHalfLengths(), p, inside);
  }
  ++t_nearest_point_queries;
  SimTK::UnitVec3 normal;
  return other.findNearestPoint(p, inside, normal);
}

// Scene obstacles are the first contact surfaces: ContactSystem adds them to Ground before any
// twin shape, and Simbody numbers surfaces body by body from Ground (MobilizedBodyIndex 0) in
// the order they were added (ContactTrackerSubsystem.cpp, realizeSubsystemTopologyImpl).
bool isObstacle(SimTK::ContactSurfaceIndex ix, int num_obstacles) {
  return static_cast<int>(ix) < num_obstacles;
}

// No faces inside: a tracked contact breaks, an untracked one stays absent.
void noOverlap(const SimTK::Contact& prior, const Transform& X_S1S2, SimTK::Contact& current) {
  if (prior.getCondition() == SimTK::Contact::NewContact ||
      prior.getCondition() == SimTK::Contact::Ongoing) {
    current = SimTK::BrokenContact(prior.getSurface1(), prior.getSurface2(), X_S1S2, SimTK::NaN);
  } else {
    current.clear();
  }
}

// TriangleMesh (surface 1) against Brick (surface 2): the mesh faces whose centroid is strictly
// inside the brick. The mesh's OBB tree prunes: a subtree whose box misses the brick is skipped,
// so a twin far from a brick costs one box test (after Simbody's bounding-sphere broad phase).
class TriangleMeshBrickTracker final : public SimTK::ContactTracker {
 public:
  TriangleMeshBrickTracker()
      : SimTK::ContactTracker(ContactGeometry::TriangleMesh::classTypeId(),
                              ContactGeometry::Brick::classTypeId()) {}

  bool trackContact(const SimTK::Contact& prior, const Transform& X_GS1,
                    const ContactGeometry& surface1, const Transform& X_GS2,
                    const ContactGeometry& surface2, Real /*cutoff*/,
                    SimTK::Contact& current) const override {
    const ContactGeometry::TriangleMesh& mesh = ContactGeometry::TriangleMesh::getAs(surface1);
    const Vec3& h = ContactGeometry::Brick::getAs(surface2).getHalfLengths();
    const Transform X_S2S1 = ~X_GS2 * X_GS1;  // the mesh in the brick's frame
    // The brick as an OBB in its own frame: corner at -h, size 2 h.
    const SimTK::OrientedBoundingBox brick(Transform(-h), 2.0 * h);
    std::set<int> faces;
    collect(mesh, mesh.getOBBTreeNode(), X_S2S1, brick, h, faces);
    const Transform X_S1S2 = ~X_S2S1;
    if (faces.empty()) {
      noOverlap(prior, X_S1S2, current);
      return true;
    }
    current = SimTK::TriangleMeshContact(prior.getSurface1(), prior.getSurface2(), X_S1S2, faces,
                                         std::set<int>());
    return true;
  }

 private:
  static void collect(const ContactGeometry::TriangleMesh& mesh,
                      const ContactGeometry::TriangleMesh::OBBTreeNode& node,
                      const Transform& X_S2S1, const SimTK::OrientedBoundingBox& brick,
                      const Vec3& h, std::set<int>& faces) {
    if (!brick.intersectsBox(X_S2S1 * node.getBounds())) return;
    if (!node.isLeafNode()) {
      collect(mesh, node.getFirstChildNode(), X_S2S1, brick, h, faces);
      collect(mesh, node.getSecondChildNode(), X_S2S1, brick, h, faces);
      return;
    }
    const SimTK::Array_<int>& triangles = node.getTriangles();
    for (const int f : triangles) {
      const Vec3 c = X_S2S1 * mesh.findCentroid(f);
      if (std::abs(c[0]) < h[0] && std::abs(c[1]) < h[1] && std::abs(c[2]) < h[2]) {
        faces.insert(f);
      }
    }
  }
};

// TriangleMesh against TriangleMesh. Twin mesh vs obstacle mesh: the TWIN mesh's faces whose
// centroid is inside the obstacle mesh (only the twin carries springs, as against a Brick). The
// obstacle's root box in the twin mesh's frame prunes the twin's OBB tree; a surviving centroid
// is tested against that box, then by one nearest-point query on the obstacle. Twin vs twin
// (self-collision) goes to Simbody's TriangleMeshTriangleMesh tracker unchanged.
class TriangleMeshObstacleTracker final : public SimTK::ContactTracker {
 public:
  explicit TriangleMeshObstacleTracker(int num_obstacles)
      : SimTK::ContactTracker(ContactGeometry::TriangleMesh::classTypeId(),
                              ContactGeometry::TriangleMesh::classTypeId()),
        num_obstacles_(num_obstacles) {}

  bool trackContact(const SimTK::Contact& prior, const Transform& X_GS1,
                    const ContactGeometry& surface1, const Transform& X_GS2,
                    const ContactGeometry& surface2, Real cutoff,
                    SimTK::Contact& current) const override {
    const bool obstacle1 = isObstacle(prior.getSurface1(), num_obstacles_);
    const bool obstacle2 = isObstacle(prior.getSurface2(), num_obstacles_);
    if (obstacle1 == obstacle2) {
      return simbody_.trackContact(prior, X_GS1, surface1, X_GS2, surface2, cutoff, current);
    }
    const ContactGeometry::TriangleMesh& twin =
        ContactGeometry::TriangleMesh::getAs(obstacle1 ? surface2 : surface1);
    const ContactGeometry::TriangleMesh& obstacle =
        ContactGeometry::TriangleMesh::getAs(obstacle1 ? surface1 : surface2);
    const Transform& X_GT = obstacle1 ? X_GS2 : X_GS1;
    const Transform& X_GO = obstacle1 ? X_GS1 : X_GS2;
    const Transform X_OT = ~X_GO * X_GT;  // the twin mesh in the obstacle's frame
    const SimTK::OrientedBoundingBox& box_O = obstacle.getOBBTreeNode().getBounds();
    const SimTK::OrientedBoundingBox box_T = ~X_OT * box_O;  // the obstacle's box, twin frame
    std::set<int> faces;
    collect(twin, twin.getOBBTreeNode(), box_T, X_OT, box_O, obstacle, faces);
    const Transform X_S1S2 = ~X_GS1 * X_GS2;
    if (faces.empty()) {
      noOverlap(prior, X_S1S2, current);
      return true;
    }
    const std::set<int> none;
    current = SimTK::TriangleMeshContact(prior.getSurface1(), prior.getSurface2(), X_S1S2,
                                         obstacle1 ? none : faces, obstacle1 ? faces : none);
    return true;
  }

 private:
  static void collect(const ContactGeometry::TriangleMesh& twin,
                      const ContactGeometry::TriangleMesh::OBBTreeNode& node,
                      const SimTK::OrientedBoundingBox& box_T, const Transform& X_OT,
                      const SimTK::OrientedBoundingBox& box_O,
                      const ContactGeometry::TriangleMesh& obstacle, std::set<int>& faces) {
    if (!box_T.intersectsBox(node.getBounds())) return;
    if (!node.isLeafNode()) {
      collect(twin, node.getFirstChildNode(), box_T, X_OT, box_O, obstacle, faces);
      collect(twin, node.getSecondChildNode(), box_T, X_OT, box_O, obstacle, faces);
      return;
    }
    for (const int f : node.getTriangles()) {
      const Vec3 c_O = X_OT * twin.findCentroid(f);
      if (!box_O.containsPoint(c_O)) continue;
      bool inside = false;
      nearestOn(obstacle, c_O, inside);
      if (inside) faces.insert(f);
    }
  }

  int num_obstacles_;
  SimTK::ContactTracker::TriangleMeshTriangleMesh simbody_;
};

// x^3 (10 - 15 x + 6 x^2): 0 at 0, 1 at 1, zero slope and curvature at both ends.
Real step5(Real x) {
  return x * x * x * (10 + x * (-15 + 6 * x));
}

// The regularised Coulomb law of Simbody's compliant contact (CompliantContactSubsystem.cpp,
// "stribeck"): with v the slip speed in units of the transition velocity, mu_s step5(v) below 1,
// from mu_s down to mu_d between 1 and 3, mu_d above; plus the viscous part uv v (uv already
// scaled by the transition velocity).
Real frictionCoefficient(Real us, Real ud, Real uv, Real v) {
  const Real dry = v >= 3 ? ud : v >= 1 ? us - (us - ud) * step5((v - 1) / 2) : us * step5(v);
  return dry + uv * v;
}

// The elastic foundation for TriangleMeshContact: twin mesh vs Brick and twin mesh vs obstacle
// mesh evaluated here (springs on the twin's faces only), everything else (twin vs twin, sphere
// vs mesh) by Simbody's ElasticFoundation. All surfaces carry the same material, so the pair's
// law is k (N/m^3), c (s/m), mu_s, mu_d, mu_v and each deformation is shared half and half.
class TwinElasticFoundation final : public SimTK::ContactForceGenerator {
 public:
  TwinElasticFoundation(const SimTK::CompliantContactSubsystem& subsystem,
                        const ContactParameters& p, int num_obstacles)
      : SimTK::ContactForceGenerator(SimTK::TriangleMeshContact::classTypeId()),
        p_(p),
        num_obstacles_(num_obstacles) {
    simbody_.setCompliantContactSubsystem(&subsystem);
  }

  void calcContactForce(const SimTK::State& state, const SimTK::Contact& overlap,
                        const SimTK::SpatialVec& V_S1S2,
                        SimTK::ContactForce& force_S1) const override {
    const int side = springSide(overlap);
    if (side == 0) {
      simbody_.calcContactForce(state, overlap, V_S1S2, force_S1);
      return;
    }
    springForce(overlap, side, V_S1S2, force_S1);
  }

  void calcContactPatch(const SimTK::State& state, const SimTK::Contact& overlap,
                        const SimTK::SpatialVec& V_S1S2,
                        SimTK::ContactPatch& patch_S1) const override {
    const int side = springSide(overlap);
    if (side == 0) {
      simbody_.calcContactPatch(state, overlap, V_S1S2, patch_S1);
      return;
    }
    // The resultant only (our callers never ask for per-element details of these contacts).
    patch_S1.clear();
    springForce(overlap, side, V_S1S2, patch_S1.m_resultant);
  }

 private:
  // 1 or 2: the surface whose faces carry the springs in one of our contacts (mesh vs Brick:
  // the mesh, surface 1 by the tracker's type order; twin mesh vs obstacle mesh: the twin);
  // 0: Simbody's.
  int springSide(const SimTK::Contact& overlap) const {
    const SimTK::ContactTrackerSubsystem& tracker =
        getCompliantContactSubsystem().getContactTrackerSubsystem();
    const ContactGeometry& shape2 = tracker.getContactSurface(overlap.getSurface2()).getShape();
    if (shape2.getTypeId() == ContactGeometry::Brick::classTypeId()) return 1;
    const ContactGeometry& shape1 = tracker.getContactSurface(overlap.getSurface1()).getShape();
    const auto mesh = ContactGeometry::TriangleMesh::classTypeId();
    if (shape1.getTypeId() != mesh || shape2.getTypeId() != mesh) return 0;
    const bool obstacle1 = isObstacle(overlap.getSurface1(), num_obstacles_);
    const bool obstacle2 = isObstacle(overlap.getSurface2(), num_obstacles_);
    if (obstacle1 == obstacle2) return 0;
    return obstacle1 ? 2 : 1;
  }

  // Springs at the spring side's listed face centroids against the other surface's exact
  // nearest point; the force on surface 2 at the springs' area-weighted centroid, expressed in
  // S1 (Simbody's ContactForce convention). V_S1S2: surface 2's spatial velocity in S1.
  void springForce(const SimTK::Contact& overlap, int side, const SimTK::SpatialVec& V_S1S2,
                   SimTK::ContactForce& force_S1) const {
    const SimTK::TriangleMeshContact& contact = SimTK::TriangleMeshContact::getAs(overlap);
    const SimTK::CompliantContactSubsystem& subsystem = getCompliantContactSubsystem();
    const SimTK::ContactTrackerSubsystem& tracker = subsystem.getContactTrackerSubsystem();
    const SimTK::ContactSurfaceIndex spring_ix =
        side == 1 ? contact.getSurface1() : contact.getSurface2();
    const SimTK::ContactSurfaceIndex other_ix =
        side == 1 ? contact.getSurface2() : contact.getSurface1();
    const ContactGeometry::TriangleMesh& mesh =
        ContactGeometry::TriangleMesh::getAs(tracker.getContactSurface(spring_ix).getShape());
    const ContactGeometry& other = tracker.getContactSurface(other_ix).getShape();
    const std::set<int>& faces =
        side == 1 ? contact.getSurface1Faces() : contact.getSurface2Faces();
    const Transform& X_S1S2 = contact.getTransform();
    // The spring mesh M and the other surface O in S1.
    const Transform X_S1M = side == 1 ? Transform() : X_S1S2;
    const Transform X_S1O = side == 1 ? X_S1S2 : Transform();
    const Transform X_OS1 = ~X_S1O;
    const Real vt = subsystem.getTransitionVelocity();
    const Real uv = p_.mu_viscous_spm * vt;  // per transition velocity

    // Accumulation point: the listed faces' area-weighted centroid.
    Vec3 centroid_S1(0);
    Real area = 0;
    for (const int f : faces) {
      centroid_S1 += mesh.getFaceArea(f) * (X_S1M * mesh.findCentroid(f));
      area += mesh.getFaceArea(f);
    }
    if (!(area > 0)) {
      force_S1.clear();
      return;
    }
    centroid_S1 /= area;

    SimTK::SpatialVec total(Vec3(0), Vec3(0));  // on surface 2, about centroid_S1, in S1
    Real energy = 0, power = 0;
    const Vec3& w = V_S1S2[0];  // angular velocity of surface 2 in S1
    const Vec3& v = V_S1S2[1];  // velocity of surface 2's origin in S1
    for (const int f : faces) {
      const Vec3 spring_S1 = X_S1M * mesh.findCentroid(f);
      bool inside = false;
      const Vec3 nearest_S1 = X_S1O * nearestOn(other, X_OS1 * spring_S1, inside);
      if (!inside) continue;
      // out_S1: from the spring out of O. The force on the spring mesh M is along it, so the
      // force on surface 2 is -out_S1 when O is surface 2 and +out_S1 when M is.
      const Vec3 out_S1 = nearest_S1 - spring_S1;
      const Real d = out_S1.norm();
      if (d == 0) continue;
      const Vec3 n = (side == 1 ? -1.0 / d : 1.0 / d) * out_S1;  // the force on S2
      // Equal materials: each surface takes half of the deformation.
      const Vec3 point_S1 = 0.5 * (spring_S1 + nearest_S1);
      const Vec3 vel = v + w % (point_S1 - X_S1S2.p());  // surface 2's point, relative to S1
      const Real ddot = -SimTK::dot(vel, n);
      const Real fK = p_.stiffness_Npm3 * mesh.getFaceArea(f) * d;
      const Real fN = fK * (1 + p_.dissipation_spm * ddot);
      if (fN <= 0) continue;  // a yanked spring pulls nothing
      Vec3 f_S1 = fN * n;
      const Vec3 slip = vel + ddot * n;  // tangential part of vel
      const Real slip_speed = slip.norm();
      if (slip_speed > SimTK::SignificantReal) {
        const Real ff = fN * frictionCoefficient(p_.mu_static, p_.mu_dynamic, uv, slip_speed / vt);
        f_S1 -= (ff / slip_speed) * slip;
        power += ff * slip_speed;
      }
      power += fK * p_.dissipation_spm * ddot * ddot;
      energy += 0.5 * fK * d;
      total += SimTK::SpatialVec((point_S1 - centroid_S1) % f_S1, f_S1);
    }
    force_S1.setTo(contact.getContactId(), centroid_S1, total, energy, power);
  }

  ContactParameters p_;
  int num_obstacles_;
  SimTK::ContactForceGenerator::ElasticFoundation simbody_;
};

}  // namespace

ContactSystem::ContactSystem(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
                             std::vector<SimTK::MobilizedBody>& bodies,
                             std::shared_ptr<const ContactModel> model)
    : model_(std::move(model)), system_(system), tracker_(system), contact_(system, tracker_) {
  const ContactParameters& p = model_->params;
  const SimTK::ContactMaterial material = materialOf(p);
  const int n = static_cast<int>(bodies.size());
  const int num_obstacles = static_cast<int>(model_->scene.obstacles.size());
  tracker_.adoptContactTracker(new TriangleMeshBrickTracker());
  tracker_.adoptContactTracker(new TriangleMeshObstacleTracker(num_obstacles));
  contact_.adoptForceGenerator(new TwinElasticFoundation(contact_, p, num_obstacles));
  contact_.setTransitionVelocity(p.transition_velocity_mps);

  // Cliques (docs/contact.md): the scene and the base share one; without self-collision every
  // twin body shares another (with the base); with it, body i joins K_{i-1} and K_i (K_{-1}
  // the base's), so that only bodies two or more joints apart touch.
  const SimTK::ContactCliqueId scene = SimTK::ContactSurface::createNewContactClique();
  const SimTK::ContactCliqueId twin = SimTK::ContactSurface::createNewContactClique();
  std::vector<SimTK::ContactCliqueId> chain;  // K_{-1} .. K_{n-1}
  for (int i = -1; i < n; ++i) chain.push_back(SimTK::ContactSurface::createNewContactClique());

  for (const CollisionShape& obstacle : model_->scene.obstacles) {
    SimTK::ContactSurface surface;
    if (obstacle.kind == ShapeKind::kBox) {
      surface = SimTK::ContactSurface(ContactGeometry::Brick(toVec3(obstacle.size / 2.0)), material,
                                      kThickness_m);
    } else if (obstacle.kind == ShapeKind::kSphere) {
      surface =
          SimTK::ContactSurface(ContactGeometry::Sphere(obstacle.size.x()), material, kThickness_m);
    } else {
      surface = SimTK::ContactSurface(toTriangleMesh(obstacle), material, kThickness_m);
    }
    surface.joinClique(scene);
    matter.updGround().updBody().addContactSurface(toTransform(obstacle.X_BS), surface);
  }
  for (const CollisionShape& shape : model_->twin_shapes) {
    if (shape.body < -1 || shape.body >= n) {
      throw ModelError(shape.where + ": collision shape of link '" + shape.link + "' is on body " +
                       std::to_string(shape.body) + " of a twin with " + std::to_string(n) +
                       " moving bodies");
    }
    SimTK::ContactSurface surface(toTriangleMesh(shape), material, kThickness_m);
    if (shape.body == -1) {
      surface.joinClique(scene);
      surface.joinClique(p.self_collision ? chain[0] : twin);
      matter.updGround().updBody().addContactSurface(toTransform(shape.X_BS), surface);
      continue;
    }
    if (p.self_collision) {
      surface.joinClique(chain[static_cast<size_t>(shape.body)]);
      surface.joinClique(chain[static_cast<size_t>(shape.body) + 1]);
    } else {
      surface.joinClique(twin);
    }
    bodies[static_cast<size_t>(shape.body)].updBody().addContactSurface(toTransform(shape.X_BS),
                                                                        surface);
  }

  body_of_mobod_.assign(static_cast<size_t>(matter.getNumBodies()), -1);
  for (int i = 0; i < n; ++i) {
    body_of_mobod_[static_cast<size_t>(bodies[static_cast<size_t>(i)].getMobilizedBodyIndex())] = i;
  }
}

void ContactSystem::report(const SimTK::State& s, ContactReport& out, bool at_rest) const {
  out = ContactReport{};
  if (!at_rest) {
    system_.realize(s, SimTK::Stage::Velocity);
    // Computes (and caches at Velocity) the contact forces the next Dynamics stage applies.
    contact_.getNumContactForces(s);
  }
  const ContactParameters& p = model_->params;
  const SimTK::ContactSnapshot& active = tracker_.getActiveContacts(s);
  for (int i = 0; i < active.getNumContacts(); ++i) {
    const SimTK::Contact& contact = active.getContact(i);
    if (contact.getCondition() == SimTK::Contact::Broken ||
        !SimTK::TriangleMeshContact::isInstance(contact)) {
      continue;
    }
    const SimTK::TriangleMeshContact& mc = SimTK::TriangleMeshContact::getAs(contact);
    const SimTK::ContactSurfaceIndex sx[2] = {contact.getSurface1(), contact.getSurface2()};
    const std::set<int>* faces[2] = {&mc.getSurface1Faces(), &mc.getSurface2Faces()};
    const ContactGeometry* shape[2];
    Transform X_GS[2];
    SimTK::SpatialVec V_GS[2];
    Real patch_area[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      const SimTK::MobilizedBody& mobod = tracker_.getMobilizedBody(sx[k]);
      shape[k] = &tracker_.getContactSurface(sx[k]).getShape();
      X_GS[k] = mobod.findFrameTransformInGround(s, tracker_.getContactSurfaceTransform(sx[k]));
      V_GS[k] =
          at_rest ? SimTK::SpatialVec(Vec3(0), Vec3(0))
                  : mobod.findFrameVelocityInGround(s, tracker_.getContactSurfaceTransform(sx[k]));
      if (shape[k]->getTypeId() != ContactGeometry::TriangleMesh::classTypeId()) continue;
      const auto& mesh = ContactGeometry::TriangleMesh::getAs(*shape[k]);
      for (const int f : *faces[k]) patch_area[k] += mesh.getFaceArea(f);
    }
    // Simbody's split of a two-mesh patch: each side carries half of the mean patch area.
    Real scale[2] = {1, 1};
    if (patch_area[0] > 0 && patch_area[1] > 0) {
      const Real mean = (patch_area[0] + patch_area[1]) / 2;
      scale[0] = mean / 2 / patch_area[0];
      scale[1] = mean / 2 / patch_area[1];
    }
    Real normal_force = 0, deepest = 0;
    for (int k = 0; k < 2; ++k) {
      if (patch_area[k] == 0) continue;
      const auto& mesh = ContactGeometry::TriangleMesh::getAs(*shape[k]);
      const int o = 1 - k;
      const Transform X_OM = ~X_GS[o] * X_GS[k];
      for (const int f : *faces[k]) {
        const Vec3 spring_G = X_GS[k] * mesh.findCentroid(f);
        bool inside = false;
        const Vec3 nearest_G = X_GS[o] * nearestOn(*shape[o], X_OM * mesh.findCentroid(f), inside);
        if (!inside) continue;
        const Vec3 d_G = spring_G - nearest_G;
        const Real d = d_G.norm();
        if (d == 0) continue;
        const Vec3 n = d_G / d;
        const Vec3 point_G = spring_G - 0.5 * d * n;
        // Velocity of the other surface's point relative to the mesh's, at the contact point.
        const Vec3 v_other = V_GS[o][1] + V_GS[o][0] % (point_G - X_GS[o].p());
        const Vec3 v_mesh = V_GS[k][1] + V_GS[k][0] % (point_G - X_GS[k].p());
        const Real ddot = -SimTK::dot(v_other - v_mesh, n);
        const Real fK = p.stiffness_Npm3 * scale[k] * mesh.getFaceArea(f) * d;
        const Real fN = fK * (1 + p.dissipation_spm * ddot);
        if (fN <= 0) continue;
        normal_force += fN;
        deepest = std::max(deepest, d);
      }
    }
    if (!(normal_force > 0)) continue;
    ++out.count;
    out.normal_force_N += normal_force;
    out.max_penetration_m = std::max(out.max_penetration_m, deepest);
    for (int k = 0; k < 2; ++k) {
      const int body = body_of_mobod_[static_cast<size_t>(
          tracker_.getMobilizedBody(sx[k]).getMobilizedBodyIndex())];
      // Bodies beyond bit 31 are counted in `count` but have no bit (ContactReport).
      if (body + 1 < 32)
        out.bodies_in_contact |= std::uint32_t{1} << static_cast<unsigned>(body + 1);
    }
  }
}

}  // namespace detail
}  // namespace haptictwin
