// The Panda at the table of examples/cell.urdf (apps/panda/panda_table.ini; docs/contact.md, "A
// session at the table"): the closed loop of the apps (simulated hand, haptic robot and twin)
// pushes the tool down onto the table top, holds it, slides it along +y and lifts it off. Its
// physics, step by step: no contact at home, contact starts when the hand's bottom face reaches
// the table, the tool stops on it, the penetration under the push is F / (k A), the slide moves
// along the table in contact, and the lift ends the contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "closed_loop_app.hpp"
#include "haptictwin/sim/closed_loop.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

const std::string kSource = HAPTICTWIN_SOURCE_DIR;

// The cell's table top (examples/cell.urdf): its top face at z = 0.25 m over x in [0.18, 0.78],
// y in [-0.5, 0.5].
constexpr double kTableTop_m = 0.25;
// The Panda's hand collision box (models/panda.urdf, panda_hand): 0.05 x 0.2 x 0.066 m, centred
// 0.033 m below the hand frame along its z, which is 0.1034 m above the tip E along E's z.
const Eigen::Vector3d kHandBoxCentre_E(0.0, 0.0, 0.033 - 0.1034);
const Eigen::Vector3d kHandBoxHalf(0.025, 0.1, 0.033);
constexpr double kHandFaceArea_m2 = 0.05 * 0.2;
constexpr int kHandBody = 6;  // panda_hand rides on the last moving body, C_6

// Lowest point (z in R, m) of the hand's collision box at the tip pose X_RE.
double lowestHandPoint(const Eigen::Isometry3d& X_RE) {
  double z = INFINITY;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner(c & 1 ? kHandBoxHalf.x() : -kHandBoxHalf.x(),
                                 c & 2 ? kHandBoxHalf.y() : -kHandBoxHalf.y(),
                                 c & 4 ? kHandBoxHalf.z() : -kHandBoxHalf.z());
    z = std::min(z, (X_RE * (kHandBoxCentre_E + corner)).z());
  }
  return z;
}

struct Sample {
  double t = 0.0;
  Eigen::Isometry3d X_RE;
  double lowest_m = 0.0;
  Vector6d hand_F_H;  // the wrench the sensor measured this step (the twin's input)
  ContactReport contact;
  double kinetic_J = 0.0;
};

app::ClosedLoopScenario tableScenario() {
  const std::string ini = test::readFile(kSource + "/apps/panda/panda_table.ini");
  const std::string scene = kSource + "/examples/cell.urdf";
  const std::vector<const char*> argv = {"test", "--scene", scene.c_str()};
  app::ClosedLoopScenario s;
  std::ostringstream out;
  EXPECT_TRUE(app::parseScenario(static_cast<int>(argv.size()), argv.data(), ini, s, out, "",
                                 "apps/panda/panda_table.ini"));
  return s;
}

// The session of the apps (runSession's loop), recording every step.
std::vector<Sample> runTable(const app::ClosedLoopScenario& s) {
  app::BuiltTwin built = app::makeTwin(s.twin, s.dt_s, "--dt");
  Twin& twin = built.twin;
  SimulatedHapticRobot robot(s.robot, s.dt_s, twin.getX_HF_setpoint());
  OperatorParameters hand_params = s.hand;
  hand_params.max_force_N = s.max_forces.at(0);
  hand_params.max_moment_Nm = s.max_moments.at(0);
  const SimulatedOperator hand(hand_params, app::makeHandTarget(s.motion, twin.getX_HF_setpoint()));
  ClosedLoop loop(twin, robot, hand, s.dt_s);
  const auto sample = [&] {
    Sample x;
    x.t = twin.getTime();
    x.X_RE = twin.getX_RE();
    x.lowest_m = lowestHandPoint(x.X_RE);
    x.hand_F_H = loop.getMeasuredWrench();
    x.contact = twin.getEngine().getContactReport();
    x.kinetic_J = twin.getEngine().calcKineticEnergy();
    return x;
  };
  std::vector<Sample> out;
  out.push_back(sample());
  const auto steps = static_cast<std::size_t>(std::llround(s.duration_s / s.dt_s));
  for (std::size_t k = 0; k < steps; ++k) {
    loop.step();
    out.push_back(sample());
  }
  EXPECT_EQ(twin.getEngine().getNumFailedSteps(), 0u);
  return out;
}

class TableSession : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new app::ClosedLoopScenario(tableScenario());
    samples_ = new std::vector<Sample>(runTable(*scenario_));
  }
  static void TearDownTestSuite() {
    delete samples_;
    delete scenario_;
  }
  static const std::vector<Sample>& samples() { return *samples_; }
  static const app::ClosedLoopScenario& scenario() { return *scenario_; }
  // The first sample at or after t (s).
  static std::size_t at(double t) {
    return static_cast<std::size_t>(std::llround(t / scenario().dt_s));
  }
  static std::size_t firstContact() {
    for (std::size_t i = 0; i < samples().size(); ++i)
      if (samples()[i].contact.count > 0) return i;
    return samples().size();
  }

 private:
  static app::ClosedLoopScenario* scenario_;
  static std::vector<Sample>* samples_;
};
app::ClosedLoopScenario* TableSession::scenario_ = nullptr;
std::vector<Sample>* TableSession::samples_ = nullptr;

TEST_F(TableSession, TheScenarioIsTheDocumentedOne) {
  EXPECT_EQ(scenario().max_forces, std::vector<double>{20.0});
  EXPECT_EQ(scenario().dt_s, 1e-3);
  ASSERT_EQ(samples().size(), at(scenario().duration_s) + 1);
}

// The home pose is contact-free: nothing touches before the hand moves (1 s), and the hand is
// 0.274 m above the table there.
TEST_F(TableSession, NoContactAtHome) {
  const Sample& home = samples().front();
  EXPECT_EQ(home.contact.count, 0);
  EXPECT_EQ(home.contact.bodies_in_contact, 0u);
  EXPECT_NEAR(home.lowest_m - kTableTop_m, 0.274, 0.001);
  for (std::size_t i = 0; i <= at(1.0); ++i) ASSERT_EQ(samples()[i].contact.count, 0) << i;
}

// Contact starts when the hand's lowest point reaches the table: not before (no contact while
// it is above), and at the first contact it is below the top by less than what one step of its
// approach can bring it (|v| dt) plus the depth at which a 5 mm face's centroid is inside while
// its lowest corner is deeper (the face's size times the tilt).
TEST_F(TableSession, ContactStartsWhenTheHandReachesTheTable) {
  const std::size_t first = firstContact();
  ASSERT_LT(first, samples().size()) << "the hand never touched the table";
  const Sample& c = samples()[first];
  const Sample& before = samples()[first - 1];
  EXPECT_GT(c.t, 1.0);
  EXPECT_LT(c.t, 3.5);
  for (std::size_t i = 0; i < first; ++i)
    ASSERT_GT(samples()[i].lowest_m, kTableTop_m - 1e-12) << "below the table without contact";
  const double step_m = before.lowest_m - c.lowest_m;
  const double tilt = std::acos(std::min(1.0, -c.X_RE.linear().col(2).z()));
  const double face_m = scenario().twin.contact.params.mesh_resolution_m;
  EXPECT_LE(c.lowest_m, kTableTop_m);
  EXPECT_GE(c.lowest_m, kTableTop_m - std::abs(step_m) - face_m * std::sin(tilt) - 1e-9);
  // Only the hand touches; the table, on Ground, is not the twin's base (bit 0 stays clear, so
  // the views tint the hand alone).
  EXPECT_EQ(c.contact.bodies_in_contact, 1u << (kHandBody + 1));
}

// The tool stops on the table: from the first contact to the lift the hand's lowest point stays
// above the table by less than the deepest penetration its energy allows, d_max =
// (F + sqrt(F^2 + 2 k A E)) / (k A) for the kinetic energy E at the first contact and the hand's
// force limit F (the foundation stores k A d^2 / 2 when the whole face is in: a tilted face
// touches with less area at first, so its corner goes deeper; the bound takes the face's tilt
// times its half diagonal on top).
TEST_F(TableSession, TheToolStopsOnTheTable) {
  const std::size_t first = firstContact();
  ASSERT_LT(first, samples().size());
  const double k = scenario().twin.contact.params.stiffness_Npm3;
  const double F = scenario().max_forces.at(0);
  const double kA = k * kHandFaceArea_m2;
  const double E = samples()[first].kinetic_J;
  const double d_max = (F + std::sqrt(F * F + 2.0 * kA * E)) / kA;
  double deepest = 0.0, worst_tilt = 0.0;
  for (std::size_t i = first; i < at(9.0); ++i) {
    const Sample& x = samples()[i];
    deepest = std::max(deepest, kTableTop_m - x.lowest_m);
    worst_tilt = std::max(worst_tilt, std::acos(std::min(1.0, -x.X_RE.linear().col(2).z())));
  }
  const double half_diagonal = std::hypot(0.025, 0.1);
  EXPECT_GT(deepest, 0.0);
  EXPECT_LT(deepest, d_max + half_diagonal * std::sin(worst_tilt))
      << "E " << E << " J, d_max " << d_max << " m, tilt " << worst_tilt << " rad";
  std::printf("first contact at %.3f s with %.4g J; deepest %.4g m (d_max %.4g m), tilt %.3g rad\n",
              samples()[first].t, E, deepest, d_max, worst_tilt);
}

// At rest under the push (4.5 to 5 s: the hand's target 0.096 m below the table top, its force
// at its 20 N limit): the contact carries the push, and the penetration is the elastic
// foundation's F / (k A) on the hand's 0.05 x 0.2 m face: the mean over the face is exactly that,
// the deepest point deeper by at most the face's tilt times its half diagonal.
TEST_F(TableSession, ThePenetrationAtRestIsTheFoundationsForcePerStiffnessAndArea) {
  const double k = scenario().twin.contact.params.stiffness_Npm3;
  const double half_diagonal = std::hypot(0.025, 0.1);
  for (std::size_t i = at(4.5); i <= at(5.0); i += 100) {
    const Sample& x = samples()[i];
    const double push_N = -x.hand_F_H[2];
    ASSERT_GT(x.contact.count, 0) << x.t;
    EXPECT_NEAR(push_N, 20.0, 0.2) << x.t;  // saturated, almost vertical
    // The twin at rest: the contact's normal force balances the push (the other forces are
    // dampers at rest); the 1 % covers the residual motion and the push's tilt.
    EXPECT_NEAR(x.contact.normal_force_N, push_N, 0.01 * push_N) << x.t;
    const double tilt = std::acos(std::min(1.0, -x.X_RE.linear().col(2).z()));
    const double d = x.contact.normal_force_N / (k * kHandFaceArea_m2);
    EXPECT_GE(x.contact.max_penetration_m, d * (1 - 1e-3)) << x.t;
    EXPECT_LE(x.contact.max_penetration_m, d * (1 + 1e-3) + half_diagonal * std::sin(tilt))
        << x.t << " s, tilt " << tilt;
    // The lowest corner is as deep as the deepest contact (the table's top is flat).
    EXPECT_NEAR(kTableTop_m - x.lowest_m, x.contact.max_penetration_m,
                0.1 * x.contact.max_penetration_m)
        << x.t;
  }
}

// The slide: from 5 s the target moves 0.15 m along +y in 3 s; the tool follows along the table,
// in contact at every step, at the table's height.
TEST_F(TableSession, SlidingMovesAlongTheTableWhileInContact) {
  const double y0 = samples()[at(5.0)].X_RE.translation().y();
  for (std::size_t i = at(5.0); i <= at(9.0); ++i) {
    const Sample& x = samples()[i];
    ASSERT_GT(x.contact.count, 0) << "lost contact while sliding at " << x.t << " s";
    ASSERT_EQ(x.contact.bodies_in_contact, 1u << (kHandBody + 1)) << x.t;
    ASSERT_LT(kTableTop_m - x.lowest_m, 1e-3) << x.t;
    ASSERT_GT(kTableTop_m - x.lowest_m, 0.0) << x.t;
  }
  const double y1 = samples()[at(9.0)].X_RE.translation().y();
  EXPECT_GT(y1 - y0, 0.12) << "the tool did not slide";
  EXPECT_LT(y1 - y0, 0.16);
  // x stayed put (the push and the slide are along -z and +y only)
  EXPECT_NEAR(samples()[at(9.0)].X_RE.translation().x(), samples()[at(5.0)].X_RE.translation().x(),
              0.01);
}

// The lift ends the contact: the last second is free, the hand well above the table.
TEST_F(TableSession, TheLiftEndsTheContact) {
  for (std::size_t i = at(11.0); i < samples().size(); ++i)
    ASSERT_EQ(samples()[i].contact.count, 0) << samples()[i].t;
  EXPECT_GT(samples().back().lowest_m, kTableTop_m + 0.1);
}

}  // namespace
}  // namespace haptictwin
