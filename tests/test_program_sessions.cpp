// The robot program of a recorded closed-loop session on every built-in robot: the simulated
// operator moves the handle (the panda app's random scenario, 3 s), the twin's t and q are
// recorded, and the retimed program must respect every limit while its waypoints still
// reconstruct the twin's trajectory within the tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "closed_loop_app.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/program/limit_check.hpp"
#include "haptictwin/program/retiming.hpp"
#include "haptictwin/sim/closed_loop.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

constexpr double kTolerance = 1e-3;  // rad or m
constexpr double kSession_s = 3.0;

// The twin's trajectory of a closed-loop session on built-in `model`, as a recording.
JointSamples recordSession(const std::string& model) {
  const std::string ini =
      test::readFile(std::string(HAPTICTWIN_SOURCE_DIR) + "/apps/panda/panda.ini");
  const std::vector<std::string> args = {"test", "--model", model, "--duration",
                                         std::to_string(kSession_s)};
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app::ClosedLoopScenario s;
  std::ostringstream out;
  EXPECT_TRUE(app::parseScenario(static_cast<int>(argv.size()), argv.data(), ini, s, out, ""));
  app::BuiltTwin built = app::makeTwin(s.twin, s.dt_s, "--dt");
  Twin& twin = built.twin;
  SimulatedHapticRobot robot(s.robot, s.dt_s, twin.getX_HF_setpoint());
  OperatorParameters hand_params = s.hand;
  hand_params.max_force_N = 40.0;
  hand_params.max_moment_Nm = 4.0;
  const SimulatedOperator hand(hand_params, app::makeHandTarget(s.motion, twin.getX_HF_setpoint()));
  ClosedLoop loop(twin, robot, hand, s.dt_s);
  JointSamples rec;
  rec.source = model + " session";
  for (const Joint& j : built.loaded.model->getJoints()) rec.joint_names.push_back(j.name);
  const auto steps = static_cast<std::size_t>(std::llround(kSession_s / s.dt_s));
  for (std::size_t k = 0; k <= steps; ++k) {
    if (k > 0) loop.step();
    rec.time_s.push_back(twin.getTime());
    for (Eigen::Index j = 0; j < twin.getQ().size(); ++j) rec.q.push_back(twin.getQ()[j]);
    rec.line.push_back(k + 2);
  }
  return rec;
}

// Every recorded row against the program's polyline at the row's source time: the reduction
// kept the program within kTolerance of each row evaluating this same expression (its distance,
// |q_i - ((1 - s) q_a + s q_b)| with s from the times), so no rounding is added to the bound.
void expectReconstructionWithinTolerance(const JointSamples& rec, const JointProgram& p) {
  std::size_t seg = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < rec.numRows(); ++i) {
    const double t = rec.time_s[i];
    while (seg + 2 < p.numPoints() && p.source_time_s[seg + 1] <= t) ++seg;
    const double ta = p.source_time_s[seg], tb = p.source_time_s[seg + 1];
    const double s = (t - ta) / (tb - ta);
    for (std::size_t j = 0; j < rec.numJoints(); ++j) {
      const double d = std::abs(rec.at(i, j) - ((1 - s) * p.at(seg, j) + s * p.at(seg + 1, j)));
      worst = std::max(worst, d);
    }
  }
  EXPECT_LE(worst, kTolerance);
}

class ProgramOfSession : public ::testing::TestWithParam<std::string> {};

TEST_P(ProgramOfSession, RetimedProgramIsWithinLimitsAndReconstructsTheTwin) {
  const RobotModel model = loadBuiltinModel(GetParam());
  const JointSamples rec = recordSession(GetParam());
  const JointProgram p = makeJointProgram(rec, kTolerance);
  ASSERT_GT(p.numPoints(), 2u) << "the hand did not move the twin";
  ASSERT_LT(p.numPoints(), rec.numRows());

  // The URDF's own limits.
  ProgramLimitOptions o;
  const std::vector<ProgramJointLimit> urdf = resolveProgramLimits(model, o);
  const RetimedProgram r = retimeProgram(p, urdf);
  EXPECT_TRUE(withinLimits(checkProgramLimits(r.program, urdf)));
  EXPECT_EQ(r.program.q, p.q);
  expectReconstructionWithinTolerance(rec, r.program);

  // Limits lowered to half the session's own peak segment velocity on each joint that moved;
  // then an acceleration limit of half the peak point acceleration that the velocity retiming
  // alone leaves (so the acceleration pass has work on real data, whatever the velocity pass
  // already slowed).
  std::vector<ProgramJointLimit> low = urdf;
  const std::vector<JointLimitCheck> peaks = checkProgramLimits(p, urdf);
  for (std::size_t j = 0; j < low.size(); ++j) {
    const double v = std::abs(peaks[j].velocity.worst_value);
    if (v > 0.0) low[j].max_velocity = 0.5 * v;
  }
  const JointProgram velocity_only = retimeProgram(p, low).program;
  for (std::size_t j = 0; j < low.size(); ++j) {
    double a = 0.0;
    for (std::size_t k = 0; k < velocity_only.numPoints(); ++k) {
      a = std::max(a, std::abs(velocity_only.pointAcceleration(k, j)));
    }
    low[j].max_acceleration = 0.5 * a;
  }
  const RetimedProgram slow = retimeProgram(p, low);
  EXPECT_GT(slow.velocity_segments, 0u);
  EXPECT_GT(slow.acceleration_passes, 0u);
  EXPECT_GT(slow.duration_after_s, slow.duration_before_s);
  EXPECT_TRUE(withinLimits(checkProgramLimits(slow.program, low)));
  EXPECT_EQ(slow.program.q, p.q);
  expectReconstructionWithinTolerance(rec, slow.program);
  for (double f : slow.segment_factor) EXPECT_GE(f, 1.0);
}

INSTANTIATE_TEST_SUITE_P(EveryBuiltinModel, ProgramOfSession,
                         ::testing::ValuesIn(listBuiltinModels()),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace haptictwin
