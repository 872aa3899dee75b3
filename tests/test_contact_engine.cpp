// The Simbody engine's contact against closed forms of the elastic foundation (docs/contact.md,
// "The model"): a flat face of area A pressed in by d carries k A d; Hunt-Crossley damping
// c k A d ddot; Simbody's regularised Coulomb friction. Chains of prismatic joints (no rotation),
// a box tool on the last body, a box table (Brick) under it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "haptictwin/engine/engine_options.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace haptictwin {
namespace {

// A closed box mesh, 12 triangles, counter-clockwise seen from outside, full edges `size` (m),
// centred in S.
CollisionMesh boxMesh(const Eigen::Vector3d& size) {
  CollisionMesh m;
  const Eigen::Vector3d h = size / 2.0;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  }
  // Faces as quads (outward normal by the right-hand rule), split into two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.push_back({q[0], q[1], q[2]});
    m.faces.push_back({q[0], q[2], q[3]});
  }
  return m;
}

Joint prismatic(const std::string& name, const Eigen::Vector3d& axis) {
  Joint j;
  j.name = name;
  j.type = JointType::kPrismatic;
  j.axis = axis;
  j.lower = -1.0;
  j.upper = 1.0;
  return j;
}

std::shared_ptr<const RobotModel> chain(std::vector<Joint> joints) {
  return std::make_shared<const RobotModel>("slider", "test", "base", "tip", 1.0, std::move(joints),
                                            Eigen::Isometry3d::Identity());
}

// Tool: a box of `tool` (m) on the last body at its origin; table: a box whose top face is the
// plane z = 0, 2 m x 2 m, 0.1 m thick, as `kind` (kBox: Brick; kMesh: its triangle mesh).
// The tool: a box of `size` (m) on `body` at its origin, its collision mesh `mesh`.
CollisionShape toolShape(int body, const Eigen::Vector3d& size, CollisionMesh mesh) {
  CollisionShape s;
  s.link = "tool";
  s.where = "test:1";
  s.kind = ShapeKind::kBox;
  s.size = size;
  s.body = body;
  s.mesh = std::move(mesh);
  return s;
}

// `table_resolution_m` > 0: the kMesh table tessellated at that edge length instead of its 12
// triangles.
std::shared_ptr<const ContactModel> toolAndTable(int last_body, const Eigen::Vector3d& tool,
                                                 const ContactParameters& params,
                                                 ShapeKind kind = ShapeKind::kBox,
                                                 double table_resolution_m = 0.0) {
  auto c = std::make_shared<ContactModel>();
  c->twin_shapes.push_back(toolShape(last_body, tool, boxMesh(tool)));
  CollisionShape t;
  t.link = "table";
  t.where = "scene:1";
  t.kind = kind;
  t.size = Eigen::Vector3d(2.0, 2.0, 0.1);
  t.X_BS.translation() << 0, 0, -0.05;
  t.mesh = table_resolution_m > 0
               ? tessellatePrimitive(ShapeKind::kBox, t.size, table_resolution_m, "scene:1")
               : boxMesh(t.size);
  c->scene.obstacles.push_back(t);
  c->params = params;
  return c;
}

constexpr double kDt = 1e-3;                  // s
const Eigen::Vector3d kTool(0.1, 0.1, 0.05);  // m
constexpr double kToolArea = 0.1 * 0.1;       // m^2, the bottom face

Vector6d push(double fx, double fz) {
  Vector6d w = Vector6d::Zero();
  w[0] = fx;
  w[2] = fz;
  return w;
}

// 1. Half-space: pushed down with F from touching at rest, the tool settles at d = F / (k A);
// the contact never breaks while pushed and the error decays within the linearised envelope.
TEST(ContactEngine, FlatFaceRestsAtForceOverStiffnessTimesArea) {
  // Weak dissipation, for the linearised envelope below (the default's strong damping is
  // nonlinear over the first swing: it grows with d from zero).
  ContactParameters cp;
  cp.dissipation_spm = 1.0;
  const TwinParameters tp;
  auto engine = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), tp, {},
                                  toolAndTable(0, kTool, cp));
  // Bottom face at z = q - 0.025: touching at q = 0.025.
  engine->setState(0.0, Eigen::VectorXd::Constant(1, 0.025), Eigen::VectorXd::Zero(1));
  const double F = 100.0;  // N
  const double d_eq = F / (cp.stiffness_Npm3 * kToolArea);
  // Linearised about rest: m x'' + (c F + d_joint + d_cart) x' + k A x = 0 (m = m_main, the
  // only body's mass): the deviation from rest decays at least as exp(-sigma t) from d_eq.
  const double m = tp.m_main_kg;
  const double sigma = (cp.dissipation_spm * F + tp.d_joint + tp.d_cart_p_Nspm) / (2.0 * m);
  bool touched = false;
  double worst_ratio = 0.0;  // max |d - d_eq| / envelope
  for (int k = 1; k <= 5000; ++k) {
    engine->step(kDt, push(0, -F));
    const ContactReport& r = engine->getContactReport();
    touched = touched || r.count > 0;
    if (touched) {
      ASSERT_EQ(r.count, 1) << "contact broke (chatter) at step " << k;
      EXPECT_EQ(r.bodies_in_contact, 0b10u);  // body 0 (the table, on Ground, is not the base)
    }
    const double d = 0.025 - engine->getQ()[0];
    // 1.5: the semi-explicit step's per-period deviation at omega dt = 0.08 and the nonlinear
    // damping (proportional to d) over the first swing.
    const double envelope = 1.5 * d_eq * std::exp(-sigma * k * kDt) + 1e-12;
    worst_ratio = std::max(worst_ratio, std::abs(d - d_eq) / envelope);
  }
  EXPECT_TRUE(touched);
  EXPECT_LE(worst_ratio, 1.0);
  const double d = 0.025 - engine->getQ()[0];
  // At rest the step's fixed point is exact (forces balance), so what is left is the envelope.
  EXPECT_NEAR(d, d_eq, 1.5 * d_eq * std::exp(-sigma * 5.0) + 1e-12);
  EXPECT_NEAR(engine->getContactReport().max_penetration_m, d, 1e-12);
  // k A times the left deviation, and the damping term c ddot k A d of the same size again.
  EXPECT_NEAR(engine->getContactReport().normal_force_N, F,
              2.0 * cp.stiffness_Npm3 * kToolArea * 1.5 * d_eq * std::exp(-sigma * 5.0) + 1e-9);
}

// Dropped onto the table at 0.5 m/s with the twin's own damping off: until the tool leaves the
// table again (false if it never does within 2 s), then its kinetic energy over the one it came
// with, its speed afterwards (m/s, > 0: upwards) and its body's effective mass (kg).
struct Bounce {
  bool left = false;
  double energy_ratio = 0.0, qd_after = 0.0, mass_kg = 0.0;
};

Bounce dropOntoTheTable(const ContactParameters& cp) {
  TwinParameters tp;
  tp.d_joint = 0.0;
  tp.d_cart_p_Nspm = 0.0;
  tp.d_cart_theta_Nmsprad = 0.0;
  auto engine = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), tp, {},
                                  toolAndTable(0, kTool, cp));
  const double v0 = 0.5;  // m/s, downwards
  engine->setState(0.0, Eigen::VectorXd::Constant(1, 0.03), Eigen::VectorXd::Constant(1, -v0));
  const double ke_before = engine->calcKineticEnergy();
  Bounce b;
  bool touched = false;
  for (int k = 0; k < 2000 && !b.left; ++k) {
    engine->step(kDt, Vector6d::Zero());
    touched = touched || engine->getContactReport().count > 0;
    b.left = touched && engine->getContactReport().count == 0;
  }
  b.energy_ratio = engine->calcKineticEnergy() / ke_before;
  b.qd_after = engine->getQd()[0];
  b.mass_kg = engine->getStepBounds().contact_body_mass_kg[0];
  return b;
}

// 1b. Dissipation: the tool leaves with less kinetic energy than it arrived with (Hunt-Crossley
// c > 0). Weak (c = 1 s/m, c v = 0.5) so that it does leave: (4/3) c v of the energy goes, the
// restitution linear estimate (docs/contact.md, "Parameters and their defaults").
TEST(ContactEngine, ImpactDissipatesEnergy) {
  ContactParameters cp;
  cp.dissipation_spm = 1.0;
  const Bounce b = dropOntoTheTable(cp);
  ASSERT_TRUE(b.left);
  EXPECT_GT(b.qd_after, 0.0);
  EXPECT_LT(b.energy_ratio, 0.99);
}

// 1c. No energy gain: without any dissipation (c = 0, the twin's damping off) the tool leaves
// with the energy it came with, up to what the step's switching of the spring can add. The
// semi-explicit step conserves 0.5 m v^2 + 0.5 K x^2 - 0.5 K dt x v exactly for the linear spring
// K = k A of the flat face, and the spring switches on and off inside a step, at most v dt deep:
// each crossing changes the energy by at most K (v dt)^2, so |KE_after / KE_before - 1| <=
// 4 K dt^2 / m. Explicit Euler (forces after the position update) would gain about pi omega dt
// (25 % here).
TEST(ContactEngine, ImpactWithoutDissipationGainsNoEnergy) {
  ContactParameters cp;
  cp.dissipation_spm = 0.0;
  const Bounce b = dropOntoTheTable(cp);
  ASSERT_TRUE(b.left);
  const double a = cp.stiffness_Npm3 * kToolArea * kDt * kDt / b.mass_kg;
  EXPECT_GT(b.qd_after, 0.0);
  EXPECT_NEAR(b.energy_ratio, 1.0, 4.0 * a);
}

// 2. Friction: z pressed with N, x pushed with F_t. Below mu_s N it creeps at the speed where
// Simbody's regularised law gives mu_s step5(v / v_t) N = F_t - d v (< v_t); above, it slides
// at (F_t - mu_d N) / (d_cart + d_joint).
double slideSpeed(double F_t, const ContactParameters& cp, const TwinParameters& tp, double N) {
  auto engine = makeSimbodyEngine(
      chain({prismatic("z", Eigen::Vector3d::UnitZ()), prismatic("x", Eigen::Vector3d::UnitX())}),
      tp, {}, toolAndTable(1, kTool, cp));
  Eigen::VectorXd q(2);
  q << 0.025 - N / (cp.stiffness_Npm3 * kToolArea), 0.0;
  engine->setState(0.0, q, Eigen::VectorXd::Zero(2));
  for (int k = 0; k < 1000; ++k) engine->step(kDt, push(F_t, -N));
  EXPECT_EQ(engine->getContactReport().count, 1);
  const double x0 = engine->getQ()[1];
  for (int k = 0; k < 500; ++k) engine->step(kDt, push(F_t, -N));
  return (engine->getQ()[1] - x0) / 0.5;
}

TEST(ContactEngine, FrictionHoldsBelowStaticAndSlidesAboveAtTheDampedSpeed) {
  ContactParameters cp;
  cp.transition_velocity_mps = 0.01;  // m/s: a narrow stiction band, to tell creep from slide
  TwinParameters tp;
  tp.d_cart_p_Nspm = 300.0;  // N s/m: the slide reaches its speed within 0.1 s on the table
  const double N = 100.0;
  const double d = tp.d_cart_p_Nspm + tp.d_joint;

  const double F_hold = 0.5 * cp.mu_static * N;
  const double v_hold = slideSpeed(F_hold, cp, tp, N);
  // Creep: solve mu_s step5(x) N + d x v_t = F_hold for x in (0, 1) by bisection.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double x = 0.5 * (lo + hi);
    const double s = x * x * x * (10 - 15 * x + 6 * x * x);
    (cp.mu_static * s * N + d * x * cp.transition_velocity_mps < F_hold ? lo : hi) = x;
  }
  const double v_creep = lo * cp.transition_velocity_mps;
  EXPECT_GT(v_hold, 0.0);
  EXPECT_LT(v_hold, cp.transition_velocity_mps);
  // The creep is steady: the measured speed is the law's within 2 % (the settling tail).
  EXPECT_NEAR(v_hold, v_creep, 0.02 * v_creep);

  const double F_slide = 1.5 * cp.mu_static * N;
  const double v_slide = slideSpeed(F_slide, cp, tp, N);
  const double v_expected = (F_slide - cp.mu_dynamic * N) / d;
  ASSERT_GT(v_expected, 3.0 * cp.transition_velocity_mps);  // in the law's sliding regime
  // Steady after 1 s (time constant m / d = 0.1 s: e^-10); the damping's discretisation is
  // first order: dt d / m = 1 %.
  EXPECT_NEAR(v_slide, v_expected, 0.01 * v_expected);
}

// 4. A mesh table (the box's 12 triangles, or tessellated at 5 cm) rests the tool where the
// Brick does: our tracker lists the tool's faces whose centroid is inside the table mesh and
// their springs meet its nearest point, exact on the flat top (the top face plane is z = 0 in
// every mesh); so the three runs integrate the same springs at the same depths and agree to
// rounding (1 nm covers 5000 steps of round-off on q ~ 0.025 m many times over). Simbody's
// mesh-mesh path (both meshes' faces, half the mean patch area) rests 0.11 mm higher on the
// refined table (changes-B.md, finding 9). The cost: nearest-point queries only for tool faces
// inside the table's box, so the same count whatever the table's triangles, at most the tracker's
// candidates plus one query per listed spring for each force evaluation and for the report; none
// while the tool hovers 1 cm above the table (inside Simbody's bounding-sphere broad phase).
TEST(ContactEngine, MeshTableRestsWhereTheBrickDoes) {
  const ContactParameters cp;
  const TwinParameters tp;
  double rest[3];
  std::uint64_t queries[3];
  const ShapeKind kinds[3] = {ShapeKind::kBox, ShapeKind::kMesh, ShapeKind::kMesh};
  const double resolutions[3] = {0.0, 0.0, 0.05};
  const int steps = 5000;
  for (int i = 0; i < 3; ++i) {
    auto engine = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), tp, {},
                                    toolAndTable(0, kTool, cp, kinds[i], resolutions[i]));
    engine->setState(0.0, Eigen::VectorXd::Constant(1, 0.025), Eigen::VectorXd::Zero(1));
    const std::uint64_t before = getThreadContactNearestPointQueries();
    for (int k = 0; k < steps; ++k) engine->step(kDt, push(0, -100.0));
    queries[i] = getThreadContactNearestPointQueries() - before;
    rest[i] = engine->getQ()[0];
    EXPECT_EQ(engine->getContactReport().count, 1);
    EXPECT_EQ(engine->getNumFailedSteps(), 0u);
  }
  std::printf("rest q: Brick %.9f m, 12-triangle table %.9f m, 5 cm table %.9f m\n", rest[0],
              rest[1], rest[2]);
  std::printf("nearest-point queries per step: 12-triangle table %.2f, 5 cm table %.2f\n",
              static_cast<double>(queries[1]) / steps, static_cast<double>(queries[2]) / steps);
  EXPECT_NEAR(rest[1], rest[0], 1e-9);
  EXPECT_NEAR(rest[2], rest[0], 1e-9);
  EXPECT_EQ(queries[0], 0u);  // the Brick is closed-form
  EXPECT_EQ(queries[2], queries[1]);
  // The tool's 12 faces: the tracker tests at most all, forces and report only the 2 listed.
  EXPECT_LE(queries[2], static_cast<std::uint64_t>(steps) * 3 * 12);
  EXPECT_GT(queries[2], 0u);

  auto hover = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), tp, {},
                                 toolAndTable(0, kTool, cp, ShapeKind::kMesh, 0.05));
  hover->setState(0.0, Eigen::VectorXd::Constant(1, 0.035), Eigen::VectorXd::Zero(1));
  const std::uint64_t before = getThreadContactNearestPointQueries();
  for (int k = 0; k < 100; ++k) hover->step(kDt, push(0, 0.0));
  EXPECT_EQ(getThreadContactNearestPointQueries() - before, 0u);
  EXPECT_EQ(hover->getContactReport().count, 0);
}

// 4b. A flat tool (1 cm lattice) pressed onto a ball of R = 5 cm: the exact Sphere (Simbody's
// SphereTriangleMesh tracker and elastic foundation) against the ball tessellated (our mesh
// path). The tessellation's vertices lie on the sphere and it contains the ball of radius
// R - delta (delta: R minus the least distance of a face plane from the centre), so every
// spring's depth is the same or less by at most delta: the mesh ball lets the tool sink
// 0 .. delta further.
TEST(ContactEngine, MeshBallRestsWhereTheSphereDoesWithinTheChordalError) {
  const ContactParameters cp;
  const TwinParameters tp;
  const double R = 0.05;
  CollisionMesh ball =
      tessellatePrimitive(ShapeKind::kSphere, Eigen::Vector3d(R, R, R), 0.004, "scene:1");
  double delta = 0;
  for (const auto& f : ball.faces) {
    const Eigen::Vector3d& a = ball.vertices[static_cast<size_t>(f[0])];
    const Eigen::Vector3d n = (ball.vertices[static_cast<size_t>(f[1])] - a)
                                  .cross(ball.vertices[static_cast<size_t>(f[2])] - a)
                                  .normalized();
    delta = std::max(delta, R - std::abs(n.dot(a)));
  }
  ASSERT_GT(delta, 0.0);
  double rest[2], swing[2];
  for (int i = 0; i < 2; ++i) {
    auto c = std::make_shared<ContactModel>();
    c->twin_shapes.push_back(  // a 1 cm lattice
        toolShape(0, kTool, tessellatePrimitive(ShapeKind::kBox, kTool, 0.01, "test:1")));
    CollisionShape o;
    o.link = "ball";
    o.where = "scene:1";
    o.kind = i == 0 ? ShapeKind::kSphere : ShapeKind::kMesh;
    o.size = Eigen::Vector3d(R, R, R);
    o.X_BS.translation() << 0, 0, -R;  // top at z = 0
    o.mesh = ball;
    c->scene.obstacles.push_back(o);
    c->params = cp;
    auto engine = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), tp, {}, c);
    engine->setState(0.0, Eigen::VectorXd::Constant(1, 0.025), Eigen::VectorXd::Zero(1));
    const std::uint64_t before = getThreadContactNearestPointQueries();
    const int steps = 5000;
    for (int k = 0; k < steps; ++k) engine->step(kDt, push(0, -100.0));
    std::printf("%s: nearest-point queries per step %.1f\n", i == 0 ? "Sphere" : "mesh ball",
                static_cast<double>(getThreadContactNearestPointQueries() - before) / steps);
    rest[i] = engine->getQ()[0];
    EXPECT_EQ(engine->getNumFailedSteps(), 0u);
    EXPECT_EQ(engine->getContactReport().count, 1);
    // Settled: the residual swing |qd| / omega, omega^2 = (dF/dd) / m with F = k pi R d^2 on a
    // ball (d the depth, 0.025 - q), well below the comparison's scale.
    const double d = 0.025 - rest[i];
    const double omega = std::sqrt(2.0 * cp.stiffness_Npm3 * M_PI * R * d / tp.m_main_kg);
    swing[i] = std::abs(engine->getQd()[0]) / omega;
    EXPECT_LT(swing[i], 0.01 * delta);
  }
  std::printf("rest q: Sphere %.7f m, mesh ball %.7f m, chordal error %.3g m\n", rest[0], rest[1],
              delta);
  const double margin = swing[0] + swing[1];
  EXPECT_GE(rest[0] - rest[1], -margin);
  EXPECT_LE(rest[0] - rest[1], delta + margin);
}

// 4c. stopMotion allocates nothing with contact: the report at zero speed is our springs'
// elastic part at the unchanged q (the flat tool: both bottom springs at the same depth d carry
// k A d in total), the same contact and penetration as before.
TEST(ContactEngine, StopMotionReportsTheElasticPartWithoutAllocating) {
  ContactParameters cp;
  cp.dissipation_spm = 1.0;  // weakly damped: still moving after 0.2 s
  auto engine = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), {}, {},
                                  toolAndTable(0, kTool, cp));
  engine->setState(0.0, Eigen::VectorXd::Constant(1, 0.025), Eigen::VectorXd::Zero(1));
  for (int k = 0; k < 200; ++k) engine->step(kDt, push(0, -100.0));  // still moving
  ASSERT_GT(std::abs(engine->getQd()[0]), 1e-3);
  const ContactReport moving = engine->getContactReport();
  const std::uint64_t before = getThreadAllocationCount();
  engine->stopMotion();
  EXPECT_EQ(getThreadAllocationCount() - before, 0u);
  const ContactReport& r = engine->getContactReport();
  EXPECT_EQ(r.count, moving.count);
  EXPECT_EQ(r.bodies_in_contact, moving.bodies_in_contact);
  EXPECT_DOUBLE_EQ(r.max_penetration_m, moving.max_penetration_m);
  EXPECT_NEAR(r.normal_force_N, cp.stiffness_Npm3 * kToolArea * r.max_penetration_m,
              1e-9 * r.normal_force_N);
  EXPECT_EQ(engine->getQd()[0], 0.0);
}

// 5. The reference engine does not model contact.
TEST(ContactEngine, ReferenceEngineRefusesContact) {
  EngineOptions options(EngineKind::kReference);
  options.contact = toolAndTable(0, kTool, ContactParameters{});
  try {
    makeEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), TwinParameters{}, options);
    FAIL() << "no ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("use --engine simbody"), std::string::npos) << e.what();
  }
}

// 5b. The step bound includes the contact: stiffer contact, a shorter stable step, named. Our
// force generator caps its damping and friction (7.), so the stiffness alone bounds the step,
// except for self-contact (Simbody's uncapped law) and viscous friction.
TEST(ContactEngine, StepBoundsIncludeTheContact) {
  const TwinParameters tp;
  auto model = chain({prismatic("z", Eigen::Vector3d::UnitZ())});
  const double free_dt = makeSimbodyEngine(model, tp)->getStepBounds().stable_dt_s;
  ContactParameters cp;
  cp.stiffness_Npm3 = 1e10;
  const StepBounds b =
      makeSimbodyEngine(model, tp, {}, toolAndTable(0, kTool, cp))->getStepBounds();
  ASSERT_NE(b.limiting_contact, nullptr);
  EXPECT_STREQ(b.limiting_contact, "stiffness_Npm3");
  EXPECT_STREQ(contactOptionOf(b.limiting_contact), "--contact-stiffness");
  EXPECT_LT(b.stable_dt_s, free_dt);
  // Closed form for one body of mass m = m_main, K = k A_half (A_half: half the tool's area),
  // the damping capped at b = budget: half of sqrt((4 - 2 budget) m / K).
  const double A_half = 0.5 * 2 * (0.1 * 0.1 + 2 * 0.1 * 0.05);
  const double K = cp.stiffness_Npm3 * A_half;
  const double budget = StepBounds::kContactDampingBudget;
  EXPECT_NEAR(b.stable_dt_s, 0.5 * std::sqrt((4 - 2 * budget) * tp.m_main_kg / K),
              1e-9 * b.stable_dt_s);
  EXPECT_NEAR(b.contact_effective_mass_kg, tp.m_main_kg, 1e-9 * tp.m_main_kg);
  ASSERT_EQ(b.contact_body_mass_kg.size(), 1u);
  EXPECT_NEAR(b.contact_body_mass_kg[0], tp.m_main_kg, 1e-9 * tp.m_main_kg);

  // Neither a tiny transition velocity nor a large dissipation shortens the step of our
  // contacts: still the stiffness' closed form.
  cp.stiffness_Npm3 = 2e7;
  cp.transition_velocity_mps = 1e-4;
  cp.dissipation_spm = 1e3;
  const StepBounds s =
      makeSimbodyEngine(model, tp, {}, toolAndTable(0, kTool, cp))->getStepBounds();
  ASSERT_NE(s.limiting_contact, nullptr);
  EXPECT_STREQ(s.limiting_contact, "stiffness_Npm3");
  EXPECT_NEAR(s.stable_dt_s,
              0.5 * std::sqrt((4 - 2 * budget) * tp.m_main_kg / (cp.stiffness_Npm3 * A_half)),
              1e-9 * s.stable_dt_s);
  // ... but they do with self-collision, where Simbody's law applies: c max_force_N and
  // 1.875 mu_s max_force_N / v_t.
  cp.self_collision = true;
  const StepBounds f =
      makeSimbodyEngine(model, tp, {}, toolAndTable(0, kTool, cp))->getStepBounds();
  ASSERT_NE(f.limiting_contact, nullptr);
  EXPECT_STREQ(f.limiting_contact, "transition_velocity_mps");
  // Viscous friction mu_v F is never capped: at 10 s/m, 2 m / (mu_v F) is shorter.
  cp = ContactParameters{};
  cp.mu_viscous_spm = 10.0;
  const StepBounds v =
      makeSimbodyEngine(model, tp, {}, toolAndTable(0, kTool, cp))->getStepBounds();
  ASSERT_NE(v.limiting_contact, nullptr);
  EXPECT_STREQ(v.limiting_contact, "mu_viscous_spm");
  EXPECT_NEAR(v.stable_dt_s, 0.5 * 2 * tp.m_main_kg / (cp.mu_viscous_spm * tp.max_force_N),
              1e-9 * v.stable_dt_s);
}

// 7. Stable by construction: a 1 kg tool pressed at max_force_N, where the law's own damping
// (b = c F dt / m = 60) and friction slope (b = 1.875 mu_s F dt / (v_t m) = 94) would make the
// explicit step diverge (b < 2 is needed). The engine caps both against the body's effective
// mass m: c_eff = budget m / (dt sum k a d), v_t,eff = 1.875 mu_s N dt / (budget m). So the tool
// settles at F / (k A) without the contact ever breaking, and a tangential push of half mu_s N
// creeps at the speed the capped law predicts (below v_t,eff).
TEST(ContactEngine, LightToolAtMaxForceRestsAndCreepsAtTheCappedLaw) {
  const ContactParameters cp;
  TwinParameters tp;
  tp.m_main_kg = 1.0;
  auto engine = makeSimbodyEngine(
      chain({prismatic("z", Eigen::Vector3d::UnitZ()), prismatic("x", Eigen::Vector3d::UnitX())}),
      tp, {}, toolAndTable(1, kTool, cp));
  const StepBounds& b = engine->getStepBounds();
  ASSERT_GE(b.stable_dt_s, kDt);  // the stiffness alone: the step is allowed
  const double m = b.contact_body_mass_kg[1];
  EXPECT_NEAR(m, tp.m_main_kg, 1e-9);  // the x direction moves the tool's body alone
  const double F = tp.max_force_N;
  ASSERT_GT(cp.dissipation_spm * F * kDt / m, 2.0);  // uncapped, the step would diverge
  ASSERT_GT(1.875 * cp.mu_static * F * kDt / (cp.transition_velocity_mps * m), 2.0);

  Eigen::VectorXd q(2);
  q << 0.025, 0.0;  // touching
  engine->setState(0.0, q, Eigen::VectorXd::Zero(2));
  const double d_eq = F / (cp.stiffness_Npm3 * kToolArea);
  const int steps = 1500;
  for (int k = 1; k <= steps; ++k) {
    engine->step(kDt, push(0, -F));
    ASSERT_EQ(engine->getContactReport().count, 1) << "contact broke (chatter) at step " << k;
  }
  // Along z both bodies move (m_z = m_main + m_other); the capped damping budget m / dt plus the
  // twin's decays the deviation (at most d_eq) at sigma = D / (2 m_z) = 37 /s: after 1.5 s
  // e^-55 of it is left, far below the rounding of q (0.025 m), itself far below 1e-9 d_eq.
  const double sigma =
      (StepBounds::kContactDampingBudget * m / kDt + tp.d_cart_p_Nspm + tp.d_joint) /
      (2.0 * (tp.m_main_kg + tp.m_other_kg));
  ASSERT_LT(std::exp(-sigma * steps * kDt), 1e-20);
  EXPECT_NEAR(0.025 - engine->getQ()[0], d_eq, 1e-9 * d_eq);
  EXPECT_NEAR(engine->getContactReport().normal_force_N, F, 1e-6 * F);

  const double N = engine->getContactReport().normal_force_N;
  const double vt = 1.875 * cp.mu_static * N * kDt / (StepBounds::kContactDampingBudget * m);
  ASSERT_GT(vt, cp.transition_velocity_mps);  // the cap is what sets it
  const double F_t = 0.5 * cp.mu_static * N;
  const double d = tp.d_cart_p_Nspm + tp.d_joint;
  // Creep: solve mu_s step5(x) N + d x v_t,eff = F_t for x in (0, 1) by bisection.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double x = 0.5 * (lo + hi);
    const double s5 = x * x * x * (10 - 15 * x + 6 * x * x);
    (cp.mu_static * s5 * N + d * x * vt < F_t ? lo : hi) = x;
  }
  const double v_creep = lo * vt;
  // The slip's time constant is m over the capped slope's budget m / dt: a few steps. Settle
  // 50 steps, then measure over 100 (0.1 s, inside the table and the joint's range).
  for (int k = 0; k < 50; ++k) engine->step(kDt, push(F_t, -F));
  const double x0 = engine->getQ()[1];
  for (int k = 0; k < 100; ++k) {
    engine->step(kDt, push(F_t, -F));
    ASSERT_EQ(engine->getContactReport().count, 1) << "contact broke while creeping";
  }
  const double v = (engine->getQ()[1] - x0) / 0.1;
  EXPECT_LT(v, vt);
  // Steady (the settling tail is e^-25), the step's discretisation of the slope: dt slope / m
  // = budget.
  EXPECT_NEAR(v, v_creep, 0.02 * v_creep);
  EXPECT_EQ(engine->getNumFailedSteps(), 0u);
}

// 6. Free space is unchanged: without a model the engine has no contact subsystems (the existing
// engine tests prove its trajectories); the report stays zero.
TEST(ContactEngine, FreeEngineReportsNoContact) {
  auto engine = makeSimbodyEngine(chain({prismatic("z", Eigen::Vector3d::UnitZ())}), {});
  engine->step(kDt, push(0, -10));
  EXPECT_EQ(engine->getContactReport().count, 0);
  EXPECT_EQ(engine->getContactReport().bodies_in_contact, 0u);
  EXPECT_EQ(engine->getStepBounds().limiting_contact, nullptr);
}

// 3. No tunnelling: the built-in Panda at 1 kHz with a cube on its hand (E at the cube's centre),
// pushed at max_force_N into a wall (Brick), its near face g in front of the cube at the home pose.
// The push does at most F g of work before contact, and the contact stores 0.5 K d^2 - F d more
// while a flat face of area a (K = k a) sinks d, so d <= (F + sqrt(F^2 + 2 K F g)) / K; the
// wall is twice that thick (an edge or corner first presents less area). The cube never passes
// it, no joint leaves its limits, no step fails. The default parameters are stable at 1 kHz for
// the default masses at the hand (docs/contact.md).
TEST(ContactEngine, PandaPushedAtMaxForceDoesNotTunnelThroughAWall) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  const TwinParameters tp;
  const ContactParameters cp;
  const Eigen::VectorXd q0 = getHomeConfiguration(getBuiltinModel("panda"), *model);
  auto probe = makeSimbodyEngine(model, tp);
  probe->setState(0.0, q0, Eigen::VectorXd::Zero(model->getNumJoints()));
  const Eigen::Isometry3d X_RE = probe->getX_RE();

  const double side = 0.08;  // m, the cube
  const double F = tp.max_force_N;
  const double K = cp.stiffness_Npm3 * side * side;
  const double gap = 0.01;  // m, beyond the cube's largest +x extent
  const double x_face = X_RE.translation().x() + 0.5 * side * std::sqrt(3.0) + gap;
  const double g = x_face - (X_RE.translation().x() + 0.5 * side);  // the most travel
  const double d_bound = (F + std::sqrt(F * F + 2.0 * K * F * g)) / K;
  const double thickness = 2.0 * d_bound;
  auto contact = std::make_shared<ContactModel>();
  CollisionShape cube;
  cube.link = "hand";
  cube.where = "test:1";
  cube.size = Eigen::Vector3d::Constant(side);
  cube.body = model->getNumJoints() - 1;
  cube.X_BS = model->getX_CE();
  cube.mesh = tessellatePrimitive(ShapeKind::kBox, cube.size, cp.mesh_resolution_m, "test:1");
  contact->twin_shapes.push_back(cube);
  // The wall's near face 1 cm beyond the cube's +x extent (in R) at the home pose, spanning 1 m.
  CollisionShape wall;
  wall.link = "wall";
  wall.where = "scene:1";
  wall.size = Eigen::Vector3d(thickness, 1.0, 1.0);
  wall.X_BS.translation() << x_face + 0.5 * thickness, X_RE.translation().y(),
      X_RE.translation().z();
  wall.mesh = tessellatePrimitive(ShapeKind::kBox, wall.size, 0.05, "scene:1");
  contact->scene.obstacles.push_back(wall);
  contact->params = cp;

  auto engine = makeSimbodyEngine(model, tp, {}, contact);
  const StepBounds& b = engine->getStepBounds();
  std::printf("Panda + cube: stable dt %.3g s (contact %.3g s, limited by %s, m_eff %.3g kg)\n",
              b.stable_dt_s, b.contact_stable_dt_s,
              b.limiting_contact ? b.limiting_contact : "damping", b.contact_effective_mass_kg);
  EXPECT_GE(b.stable_dt_s, 1e-3);
  engine->setState(0.0, q0, Eigen::VectorXd::Zero(model->getNumJoints()));
  double deepest = 0.0;
  bool touched = false;
  for (int k = 0; k < 3000; ++k) {
    engine->step(1e-3, push(F, 0));
    const ContactReport& r = engine->getContactReport();
    touched = touched || r.count > 0;
    deepest = std::max(deepest, r.max_penetration_m);
    // The cube's centre stays in front of the wall's far face.
    ASSERT_LT(engine->getX_RE().translation().x(), x_face + thickness) << "step " << k;
    for (int i = 0; i < model->getNumJoints(); ++i) {
      const Joint& j = model->getJoint(i);
      ASSERT_GE(engine->getQ()[i], j.lower) << j.name;
      ASSERT_LE(engine->getQ()[i], j.upper) << j.name;
    }
  }
  std::printf("deepest spring %.4g m (flat-face bound %.4g m, wall %.4g m)\n", deepest, d_bound,
              thickness);
  EXPECT_TRUE(touched);
  EXPECT_LE(deepest, d_bound);
  EXPECT_EQ(engine->getNumFailedSteps(), 0u);
}

// Heap allocations per step (docs/contact.md, "Cost"): measured and recorded, not asserted to be
// zero: Simbody's tracker and compliant contact allocate (ContactSnapshot maps, the broad phase's
// arrays, the force cache's Array_); the free engine still allocates nothing.
double allocationsPerStep(Engine& engine, double fz, int steps) {
  for (int k = 0; k < 10; ++k) engine.step(kDt, push(0, fz));
  const std::uint64_t before = getThreadAllocationCount();
  for (int k = 0; k < steps; ++k) engine.step(kDt, push(0, fz));
  return static_cast<double>(getThreadAllocationCount() - before) / steps;
}

TEST(ContactEngine, AllocationsPerStep) {
  const auto model = chain({prismatic("z", Eigen::Vector3d::UnitZ())});
  auto free_engine = makeSimbodyEngine(model, {});
  EXPECT_EQ(allocationsPerStep(*free_engine, 0.0, 100), 0.0);

  auto far = makeSimbodyEngine(model, {}, {}, toolAndTable(0, kTool, ContactParameters{}));
  far->setState(0.0, Eigen::VectorXd::Constant(1, 0.9), Eigen::VectorXd::Zero(1));
  const double far_allocs = allocationsPerStep(*far, 0.0, 100);

  auto touching = makeSimbodyEngine(model, {}, {}, toolAndTable(0, kTool, ContactParameters{}));
  touching->setState(0.0, Eigen::VectorXd::Constant(1, 0.025), Eigen::VectorXd::Zero(1));
  const double touching_allocs = allocationsPerStep(*touching, -100.0, 100);
  EXPECT_EQ(touching->getContactReport().count, 1);
  RecordProperty("allocations_per_step_far", std::to_string(far_allocs));
  RecordProperty("allocations_per_step_touching", std::to_string(touching_allocs));
  std::printf(
      "allocations per step: free 0, contact model far from the table %.1f, touching %.1f\n",
      far_allocs, touching_allocs);
}

}  // namespace
}  // namespace haptictwin
