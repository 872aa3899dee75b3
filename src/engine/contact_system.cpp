#include "contact_system.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "simbody_conversions.hpp"

#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/engine/step_bounds.hpp"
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

// The obstacle's bounding box in its own frame: the brick and the sphere exactly, a mesh its OBB
// tree's root.
SimTK::OrientedBoundingBox boundsOf(const ContactGeometry& other) {
  if (other.getTypeId() == ContactGeometry::Brick::classTypeId()) {
    const Vec3& h = ContactGeometry::Brick::getAs(other).getHalfLengths();
    return SimTK::OrientedBoundingBox(Transform(-h), 2.0 * h);
  }
  if (other.getTypeId() == ContactGeometry::Sphere::classTypeId()) {
    const Vec3 r(ContactGeometry::Sphere::getAs(other).getRadius());
    return SimTK::OrientedBoundingBox(Transform(-r), 2.0 * r);
  }
  return ContactGeometry::TriangleMesh::getAs(other).getOBBTreeNode().getBounds();
}

// Whether every point of the box `node_M` (in M) is inside box_O (in O): then every face
// below it has its centroid inside box_O.
bool boxInside(const SimTK::OrientedBoundingBox& node_M, const Transform& X_OM,
               const SimTK::OrientedBoundingBox& box_O) {
  Vec3 corners[8];
  node_M.getCorners(corners);
  for (const Vec3& c : corners) {
    if (!box_O.containsPoint(X_OM * c)) return false;
  }
  return true;
}

// The faces of the twin mesh M whose centroid is inside the obstacle O (Brick, Sphere or
// TriangleMesh), with the nearest surface point of O to each (in O): visit(face, centroid_O,
// nearest_O) for each, in the order of M's OBB tree; stops early when visit returns false.
// box_M (O's bounds in M) prunes M's tree and box_O rejects a centroid before the nearest-point
// query; below a node wholly inside box_O neither test is needed (`within`). No allocation.
template <class Visit>
bool visitInsideFaces(const ContactGeometry::TriangleMesh& mesh,
                      const ContactGeometry::TriangleMesh::OBBTreeNode& node,
                      const SimTK::OrientedBoundingBox& box_M, const Transform& X_OM,
                      const SimTK::OrientedBoundingBox& box_O, const ContactGeometry& other,
                      Visit& visit, bool within) {
  if (!within) {
    if (!box_M.intersectsBox(node.getBounds())) return true;
    within = boxInside(node.getBounds(), X_OM, box_O);
  }
  if (!node.isLeafNode()) {
    return visitInsideFaces(mesh, node.getFirstChildNode(), box_M, X_OM, box_O, other, visit,
                            within) &&
           visitInsideFaces(mesh, node.getSecondChildNode(), box_M, X_OM, box_O, other, visit,
                            within);
  }
  for (const int f : node.getTriangles()) {
    const Vec3 c_O = X_OM * mesh.findCentroid(f);
    if (!within && !box_O.containsPoint(c_O)) continue;
    bool inside = false;
    const Vec3 nearest_O = nearestOn(other, c_O, inside);
    if (inside && !visit(f, c_O, nearest_O)) return false;
  }
  return true;
}

template <class Visit>
void forEachInsideFace(const ContactGeometry::TriangleMesh& mesh, const Transform& X_OM,
                       const ContactGeometry& other, Visit&& visit) {
  const SimTK::OrientedBoundingBox box_O = boundsOf(other);
  const SimTK::OrientedBoundingBox box_M = ~X_OM * box_O;
  visitInsideFaces(mesh, mesh.getOBBTreeNode(), box_M, X_OM, box_O, other, visit, false);
}

// Our tracker for a twin mesh against an obstacle: a Brick (the mesh is surface 1 by the type
// order), a Sphere (surface 1, the mesh surface 2) or an obstacle mesh (either). It only decides
// whether some twin face's centroid is inside the obstacle (stopping at the first) and lists
// that one face: the force generator and the report enumerate the inside faces themselves
// (visitInsideFaces) into storage reserved once, so a contact costs Simbody's few allocations
// for its Contact and not a std::set node per face. Twin mesh vs twin mesh (self-collision) goes
// to Simbody's TriangleMeshTriangleMesh tracker unchanged.
class TwinObstacleTracker final : public SimTK::ContactTracker {
 public:
  TwinObstacleTracker(SimTK::ContactGeometryTypeId type1, SimTK::ContactGeometryTypeId type2,
                      int num_obstacles)
      : SimTK::ContactTracker(type1, type2), num_obstacles_(num_obstacles) {}

  bool trackContact(const SimTK::Contact& prior, const Transform& X_GS1,
                    const ContactGeometry& surface1, const Transform& X_GS2,
                    const ContactGeometry& surface2, Real cutoff,
                    SimTK::Contact& current) const override {
    const bool obstacle1 = isObstacle(prior.getSurface1(), num_obstacles_);
    const bool obstacle2 = isObstacle(prior.getSurface2(), num_obstacles_);
    if (obstacle1 == obstacle2) {  // only twin mesh vs twin mesh
      return simbody_.trackContact(prior, X_GS1, surface1, X_GS2, surface2, cutoff, current);
    }
    const ContactGeometry::TriangleMesh& twin =
        ContactGeometry::TriangleMesh::getAs(obstacle1 ? surface2 : surface1);
    const ContactGeometry& obstacle = obstacle1 ? surface1 : surface2;
    const Transform& X_GT = obstacle1 ? X_GS2 : X_GS1;
    const Transform& X_GO = obstacle1 ? X_GS1 : X_GS2;
    const Transform X_OT = ~X_GO * X_GT;  // the twin mesh in the obstacle's frame
    const Transform X_S1S2 = obstacle1 ? X_OT : ~X_OT;
    // Simbody's broad phase compares bounding spheres, which for a table or a fence hold most of
    // the arm: the twin mesh's sphere against the obstacle's box rejects those pairs before any
    // box is transformed (about half of the untouched cell's tracking cost).
    const SimTK::OrientedBoundingBox box_O = boundsOf(obstacle);
    Vec3 centre_T;
    Real radius = 0;
    twin.getBoundingSphere(centre_T, radius);
    const Vec3 centre_O = X_OT * centre_T;
    int first = -1;
    if ((box_O.findNearestPoint(centre_O) - centre_O).normSqr() < radius * radius) {
      forEachInsideFace(twin, X_OT, obstacle, [&first](int f, const Vec3&, const Vec3&) {
        first = f;
        return false;
      });
    }
    if (first < 0) {
      noOverlap(prior, X_S1S2, current);
      return true;
    }
    const std::set<int> one{first}, none;
    current = SimTK::TriangleMeshContact(prior.getSurface1(), prior.getSurface2(), X_S1S2,
                                         obstacle1 ? none : one, obstacle1 ? one : none);
    return true;
  }

 private:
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

}  // namespace

// One spring of our law (docs/contact.md, "The model"), everything in S1.
struct Spring {
  Vec3 point_S1;  // contact point, halfway between the face centroid and the nearest point (m)
  Vec3 n_S1;      // unit direction of the force on surface 2
  Vec3 vel_S1;    // surface 2's point's velocity relative to surface 1 (m/s)
  Real d = 0;     // penetration: face centroid to the other surface's nearest point (m)
  Real fK = 0;    // elastic force k a d (N)
  Real fN = 0;    // normal force fK (1 + c_eff ddot) (N); <= 0: yanked, no force
};

// What one of our contacts amounts to, for the force and the report alike.
struct SpringSum {
  Vec3 centroid_S1{0};  // the listed faces' area-weighted centroid: the force's point (m)
  Real area_m2 = 0;     // their area
  Real elastic_N = 0;   // sum of fK
  Real normal_N = 0;    // sum of the positive fN
  Real deepest_m = 0;   // the deepest spring producing force
  Real c_eff_spm = 0;   // the dissipation after its cap (s/m)
  Real vt_eff_mps = 0;  // the transition velocity after its cap (m/s)
};

// The elastic foundation for TriangleMeshContact: twin mesh vs Brick, vs Sphere and vs obstacle
// mesh evaluated here (springs on the twin's faces only); twin vs twin (self-collision) by
// Simbody's ElasticFoundation. All surfaces carry the same material, so the pair's law is k
// (N/m^3), c (s/m), mu_s, mu_d, mu_v and each deformation is shared half and half.
//
// Stable by construction (docs/contact.md, "Stable by construction"): with m the effective mass
// of the twin body carrying the springs, n its contacts and dt the step, the Hunt-Crossley
// damping c sum fK and the friction slope 1.875 mu_s N / v_t each add at most
// kContactDampingBudget / n to b = D dt / m: c_eff = min(c, budget m / (n dt sum fK)),
// v_t,eff = max(v_t, 1.875 mu_s N n dt / (budget m)). Below those forces the law is exactly the
// parameters'.
class TwinElasticFoundation final : public SimTK::ContactForceGenerator {
 public:
  TwinElasticFoundation(const SimTK::CompliantContactSubsystem& subsystem,
                        const ContactParameters& p, int num_obstacles,
                        const ContactSystem::Budget& budget, size_t max_faces)
      : SimTK::ContactForceGenerator(SimTK::TriangleMeshContact::classTypeId()),
        p_(p),
        num_obstacles_(num_obstacles),
        budget_(budget) {
    simbody_.setCompliantContactSubsystem(&subsystem);
    springs_.reserve(max_faces);  // no allocation per step
  }

  void calcContactForce(const SimTK::State& state, const SimTK::Contact& overlap,
                        const SimTK::SpatialVec& V_S1S2,
                        SimTK::ContactForce& force_S1) const override {
    const int side = springSide(overlap);
    if (side == 0) {
      simbody_.calcContactForce(state, overlap, V_S1S2, force_S1);
      return;
    }
    springForce(state, overlap, side, V_S1S2, force_S1);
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
    springForce(state, overlap, side, V_S1S2, patch_S1.m_resultant);
  }

  // 1 or 2: the surface whose faces carry the springs in one of our contacts (mesh vs Brick:
  // the mesh, surface 1 by the tracker's type order; Sphere vs mesh: the mesh, surface 2; twin
  // mesh vs obstacle mesh: the twin); 0: Simbody's (twin vs twin).
  int springSide(const SimTK::Contact& overlap) const {
    const SimTK::ContactTrackerSubsystem& tracker =
        getCompliantContactSubsystem().getContactTrackerSubsystem();
    const ContactGeometry& shape2 = tracker.getContactSurface(overlap.getSurface2()).getShape();
    if (shape2.getTypeId() == ContactGeometry::Brick::classTypeId()) return 1;
    const ContactGeometry& shape1 = tracker.getContactSurface(overlap.getSurface1()).getShape();
    if (shape1.getTypeId() == ContactGeometry::Sphere::classTypeId()) return 2;
    const auto mesh = ContactGeometry::TriangleMesh::classTypeId();
    if (shape1.getTypeId() != mesh || shape2.getTypeId() != mesh) return 0;
    const bool obstacle1 = isObstacle(overlap.getSurface1(), num_obstacles_);
    const bool obstacle2 = isObstacle(overlap.getSurface2(), num_obstacles_);
    if (obstacle1 == obstacle2) return 0;
    return obstacle1 ? 2 : 1;
  }

  // The springs of one of our contacts (springSide != 0) into springs_, and their sums, with
  // the capped c and v_t. V_S1S2: surface 2's spatial velocity in S1 (zero: at rest).
  SpringSum evaluate(const SimTK::State& state, const SimTK::TriangleMeshContact& contact, int side,
                     const SimTK::SpatialVec& V_S1S2) const {
    const SimTK::ContactTrackerSubsystem& tracker =
        getCompliantContactSubsystem().getContactTrackerSubsystem();
    const SimTK::ContactSurfaceIndex spring_ix =
        side == 1 ? contact.getSurface1() : contact.getSurface2();
    const SimTK::ContactSurfaceIndex other_ix =
        side == 1 ? contact.getSurface2() : contact.getSurface1();
    const ContactGeometry::TriangleMesh& mesh =
        ContactGeometry::TriangleMesh::getAs(tracker.getContactSurface(spring_ix).getShape());
    const ContactGeometry& other = tracker.getContactSurface(other_ix).getShape();
    const Transform& X_S1S2 = contact.getTransform();
    // The spring mesh M and the other surface O in S1.
    const Transform X_S1M = side == 1 ? Transform() : X_S1S2;
    const Transform X_S1O = side == 1 ? X_S1S2 : Transform();

    SpringSum sum;
    springs_.clear();
    const Vec3& w = V_S1S2[0];  // angular velocity of surface 2 in S1
    const Vec3& v = V_S1S2[1];  // velocity of surface 2's origin in S1
    forEachInsideFace(mesh, ~X_S1O * X_S1M, other,
                      [&](int f, const Vec3& centroid_O, const Vec3& nearest_O) {
                        const Vec3 spring_S1 = X_S1O * centroid_O;
                        const Vec3 nearest_S1 = X_S1O * nearest_O;
                        // out_S1: from the spring out of O. The force on the spring mesh M is along
                        // it, so the force on surface 2 is -out_S1 when O is surface 2 and +out_S1
                        // when M is.
                        const Vec3 out_S1 = nearest_S1 - spring_S1;
                        const Real d = out_S1.norm();
                        if (d == 0 || springs_.size() == springs_.capacity()) return true;
                        const Real a = mesh.getFaceArea(f);
                        sum.centroid_S1 += a * spring_S1;
                        sum.area_m2 += a;
                        Spring sp;
                        sp.n_S1 = (side == 1 ? -1.0 / d : 1.0 / d) * out_S1;
                        sp.point_S1 = 0.5 * (spring_S1 + nearest_S1);  // equal materials: half each
                        sp.vel_S1 = v + w % (sp.point_S1 - X_S1S2.p());
                        sp.d = d;
                        sp.fK = p_.stiffness_Npm3 * a * d;
                        sum.elastic_N += sp.fK;
                        springs_.push_back(sp);
                        return true;
                      });
    if (!(sum.area_m2 > 0)) return sum;
    sum.centroid_S1 /= sum.area_m2;

    // The caps, against the spring body's effective mass shared among its contacts.
    Real m_over_n_dt = SimTK::Infinity;  // m / (n dt), kg/s
    const int body = bodyOf(tracker, spring_ix);
    if (budget_.dt_s > 0 && body >= 0 && body < static_cast<int>(budget_.mass_kg.size())) {
      const int n = contactsOf(tracker, state, tracker.getMobilizedBody(spring_ix));
      m_over_n_dt = budget_.mass_kg[static_cast<size_t>(body)] / (std::max(n, 1) * budget_.dt_s);
    }
    const Real budget = StepBounds::kContactDampingBudget;
    sum.c_eff_spm = sum.elastic_N > 0
                        ? std::min(p_.dissipation_spm, budget * m_over_n_dt / sum.elastic_N)
                        : p_.dissipation_spm;
    for (Spring& sp : springs_) {
      const Real ddot = -SimTK::dot(sp.vel_S1, sp.n_S1);
      sp.fN = sp.fK * (1 + sum.c_eff_spm * ddot);
      if (sp.fN <= 0) continue;  // a yanked spring pulls nothing
      sum.normal_N += sp.fN;
      sum.deepest_m = std::max(sum.deepest_m, sp.d);
    }
    sum.vt_eff_mps = std::max(p_.transition_velocity_mps,
                              1.875 * p_.mu_static * sum.normal_N / (budget * m_over_n_dt));
    return sum;
  }

  // What the last force evaluation of this contact at exactly this placement and velocity
  // found (the report follows the force evaluation at the same State: Simbody computes
  // X_S1S2 and V_S1S2 as ContactSystem::report does, so they compare equal). False: evaluate.
  bool recall(const SimTK::TriangleMeshContact& contact, const SimTK::SpatialVec& V_S1S2,
              SpringSum& sum) const {
    for (const Record& r : records_) {
      if (r.id.isValid() && r.id == contact.getContactId() && r.V_S1S2 == V_S1S2 &&
          r.X_S1S2.p() == contact.getTransform().p() &&
          r.X_S1S2.R() == contact.getTransform().R()) {
        sum = r.sum;
        return true;
      }
    }
    return false;
  }

  void forget() const {
    for (Record& r : records_) r.id.invalidate();
  }

 private:
  static int bodyOf(const SimTK::ContactTrackerSubsystem& tracker, SimTK::ContactSurfaceIndex ix,
                    const std::vector<int>& body_of_mobod) {
    const auto mobod = static_cast<size_t>(tracker.getMobilizedBody(ix).getMobilizedBodyIndex());
    return mobod < body_of_mobod.size() ? body_of_mobod[mobod] : -1;
  }
  int bodyOf(const SimTK::ContactTrackerSubsystem& tracker, SimTK::ContactSurfaceIndex ix) const {
    return bodyOf(tracker, ix, budget_.body_of_mobod);
  }

  // The contacts (not broken) the mobilized body takes part in: they share its budget.
  static int contactsOf(const SimTK::ContactTrackerSubsystem& tracker, const SimTK::State& state,
                        const SimTK::MobilizedBody& mobod) {
    const SimTK::ContactSnapshot& active = tracker.getActiveContacts(state);
    const SimTK::MobilizedBodyIndex ix = mobod.getMobilizedBodyIndex();
    int n = 0;
    for (int i = 0; i < active.getNumContacts(); ++i) {
      const SimTK::Contact& c = active.getContact(i);
      if (c.getCondition() == SimTK::Contact::Broken) continue;
      if (tracker.getMobilizedBody(c.getSurface1()).getMobilizedBodyIndex() == ix ||
          tracker.getMobilizedBody(c.getSurface2()).getMobilizedBodyIndex() == ix) {
        ++n;
      }
    }
    return n;
  }

  // The force on surface 2 at the springs' area-weighted centroid, expressed in S1 (Simbody's
  // ContactForce convention), with friction against the slip at each spring.
  void springForce(const SimTK::State& state, const SimTK::Contact& overlap, int side,
                   const SimTK::SpatialVec& V_S1S2, SimTK::ContactForce& force_S1) const {
    const SimTK::TriangleMeshContact& contact = SimTK::TriangleMeshContact::getAs(overlap);
    const SpringSum sum = evaluate(state, contact, side, V_S1S2);
    remember(contact, V_S1S2, sum);
    if (!(sum.area_m2 > 0)) {
      force_S1.clear();
      return;
    }
    const Real vt = sum.vt_eff_mps;
    const Real uv = p_.mu_viscous_spm * vt;     // per transition velocity
    SimTK::SpatialVec total(Vec3(0), Vec3(0));  // on surface 2, about the centroid, in S1
    Real energy = 0, power = 0;
    for (const Spring& sp : springs_) {
      if (sp.fN <= 0) continue;
      energy += 0.5 * sp.fK * sp.d;
      Vec3 f_S1 = sp.fN * sp.n_S1;
      const Real ddot = -SimTK::dot(sp.vel_S1, sp.n_S1);
      const Vec3 slip = sp.vel_S1 + ddot * sp.n_S1;  // tangential part of vel
      const Real slip_speed = slip.norm();
      if (slip_speed > SimTK::SignificantReal) {
        const Real ff =
            sp.fN * frictionCoefficient(p_.mu_static, p_.mu_dynamic, uv, slip_speed / vt);
        f_S1 -= (ff / slip_speed) * slip;
        power += ff * slip_speed;
      }
      power += sp.fK * sum.c_eff_spm * ddot * ddot;
      total += SimTK::SpatialVec((sp.point_S1 - sum.centroid_S1) % f_S1, f_S1);
    }
    force_S1.setTo(contact.getContactId(), sum.centroid_S1, total, energy, power);
  }

  struct Record {
    SimTK::ContactId id;  // invalid: empty
    Transform X_S1S2;
    SimTK::SpatialVec V_S1S2;
    SpringSum sum;
  };

  void remember(const SimTK::TriangleMeshContact& contact, const SimTK::SpatialVec& V_S1S2,
                const SpringSum& sum) const {
    Record* slot = &records_[next_record_];
    for (Record& r : records_) {
      if (r.id == contact.getContactId()) slot = &r;
    }
    if (slot == &records_[next_record_]) next_record_ = (next_record_ + 1) % records_.size();
    *slot = Record{contact.getContactId(), contact.getTransform(), V_S1S2, sum};
  }

  ContactParameters p_;
  int num_obstacles_;
  const ContactSystem::Budget& budget_;
  // The last force evaluations, for the report (a ring: contacts are few).
  mutable std::array<Record, 64> records_;
  mutable size_t next_record_ = 0;
  mutable std::vector<Spring> springs_;  // scratch, reserved for the largest twin mesh
  SimTK::ContactForceGenerator::ElasticFoundation simbody_;
};

ContactSystem::ContactSystem(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
                             std::vector<SimTK::MobilizedBody>& bodies,
                             std::shared_ptr<const ContactModel> model)
    : model_(std::move(model)), system_(system), tracker_(system), contact_(system, tracker_) {
  const ContactParameters& p = model_->params;
  const SimTK::ContactMaterial material = materialOf(p);
  const int n = static_cast<int>(bodies.size());
  const int num_obstacles = static_cast<int>(model_->scene.obstacles.size());
  // Simbody keeps (and leaks) the default trackers these replace: 32 bytes once per engine
  // (tools/lsan-suppressions.txt).
  const auto mesh = ContactGeometry::TriangleMesh::classTypeId();
  tracker_.adoptContactTracker(
      new TwinObstacleTracker(mesh, ContactGeometry::Brick::classTypeId(), num_obstacles));
  tracker_.adoptContactTracker(
      new TwinObstacleTracker(ContactGeometry::Sphere::classTypeId(), mesh, num_obstacles));
  tracker_.adoptContactTracker(new TwinObstacleTracker(mesh, mesh, num_obstacles));
  size_t max_faces = 0;
  for (const CollisionShape& shape : model_->twin_shapes) {
    max_faces = std::max(max_faces, shape.mesh.faces.size());
  }
  auto* generator = new TwinElasticFoundation(contact_, p, num_obstacles, budget_, max_faces);
  generator_ = generator;
  contact_.adoptForceGenerator(generator);  // the subsystem owns it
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

  budget_.body_of_mobod.assign(static_cast<size_t>(matter.getNumBodies()), -1);
  for (int i = 0; i < n; ++i) {
    budget_.body_of_mobod[static_cast<size_t>(
        bodies[static_cast<size_t>(i)].getMobilizedBodyIndex())] = i;
  }
}

void ContactSystem::setBodyMasses(const std::vector<double>& mass_kg) {
  budget_.mass_kg = mass_kg;
}

bool ContactSystem::setStepSize(double dt_s) noexcept {
  if (dt_s == budget_.dt_s) return false;
  budget_.dt_s = dt_s;
  generator_->forget();
  return true;
}

void ContactSystem::report(const SimTK::State& s, ContactReport& result, bool at_rest) const {
  // Built here and assigned at the end: a throw (Simbody's realization) leaves `result` whole.
  ContactReport out;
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
    const int side = generator_->springSide(contact);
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
    if (side != 0) {
      // Ours: exactly the springs the force generator applies, with its caps.
      const SimTK::SpatialVec V_S1S2 =
          SimTK::findRelativeVelocity(X_GS[0], V_GS[0], X_GS[1], V_GS[1]);
      SpringSum sum;
      if (at_rest || !generator_->recall(mc, V_S1S2, sum))
        sum = generator_->evaluate(s, mc, side, V_S1S2);
      normal_force = sum.normal_N;
      deepest = sum.deepest_m;
    }
    for (int k = 0; k < 2 && side == 0; ++k) {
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
    const int num_obstacles = static_cast<int>(model_->scene.obstacles.size());
    for (int k = 0; k < 2; ++k) {
      // The scene's obstacles are on Ground too, but they are not the twin's base.
      if (isObstacle(sx[k], num_obstacles)) continue;
      const int body = budget_.body_of_mobod[static_cast<size_t>(
          tracker_.getMobilizedBody(sx[k]).getMobilizedBodyIndex())];
      // Bodies beyond bit 31 are counted in `count` but have no bit (ContactReport).
      if (body + 1 < 32)
        out.bodies_in_contact |= std::uint32_t{1} << static_cast<unsigned>(body + 1);
    }
  }
  result = out;
}

}  // namespace detail
}  // namespace haptictwin
