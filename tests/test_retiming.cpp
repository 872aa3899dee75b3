// Retiming a program to its joints' limits (retiming.hpp) and the check that reports where a
// program exceeds them (limit_check.hpp), on synthetic programs whose excess is known.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/program/joint_samples.hpp"
#include "haptictwin/program/limit_check.hpp"
#include "haptictwin/program/retiming.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr std::int64_t kSegment_ns = 100'000'000;  // 0.1 s

// A program of `segments` segments of 0.1 s on `joints` joints, q from `q_of(point, joint)`.
template <class F>
JointProgram makeProgram(std::size_t joints, std::size_t segments, F q_of) {
  JointProgram p;
  for (std::size_t j = 0; j < joints; ++j) p.joint_names.push_back("j" + std::to_string(j));
  for (std::size_t k = 0; k <= segments; ++k) {
    p.time_ns.push_back(static_cast<std::int64_t>(k) * kSegment_ns);
    for (std::size_t j = 0; j < joints; ++j) p.q.push_back(q_of(k, j));
    p.source_time_s.push_back(0.5 + static_cast<double>(k) * 0.1);
    p.source_line.push_back(2 + 10 * k);
  }
  return p;
}

std::vector<ProgramJointLimit> limits(std::size_t joints, double vmax, double amax = 0.0) {
  std::vector<ProgramJointLimit> l(joints);
  for (std::size_t j = 0; j < joints; ++j) {
    l[j].joint = "j" + std::to_string(j);
    l[j].max_velocity = vmax;
    l[j].max_acceleration = amax;
  }
  return l;
}

// 3 joints, 10 segments at 0.4 rad/s each, except joint 1 on segment 4: 2.5 x the 1 rad/s limit.
constexpr double kFactor = 2.5;
constexpr std::size_t kFast = 4, kFastJoint = 1;
JointProgram oneFastSegment() {
  return makeProgram(3, 10, [](std::size_t k, std::size_t j) {
    double q = 0.1 * static_cast<double>(j);
    for (std::size_t s = 0; s < k; ++s) {
      q += (s == kFast && j == kFastJoint) ? kFactor * 0.1 : 0.04 * (j == 2 ? -1.0 : 1.0);
    }
    return q;
  });
}

TEST(Retiming, OneSegmentAboveAVelocityLimitByAKnownFactorIsSlowedToExactlyTheLimit) {
  const JointProgram before = oneFastSegment();
  const std::vector<ProgramJointLimit> lim = limits(3, 1.0);
  const RetimedProgram r = retimeProgram(before, lim);
  const JointProgram& after = r.program;

  // The path: every waypoint's q bit for bit.
  ASSERT_EQ(after.q.size(), before.q.size());
  for (std::size_t i = 0; i < before.q.size(); ++i) EXPECT_EQ(after.q[i], before.q[i]) << i;
  EXPECT_EQ(after.source_line, before.source_line);
  // Every other segment's duration is identical.
  for (std::size_t k = 0; k < before.numSegments(); ++k) {
    const std::int64_t d0 = before.time_ns[k + 1] - before.time_ns[k];
    const std::int64_t d1 = after.time_ns[k + 1] - after.time_ns[k];
    if (k == kFast) continue;
    EXPECT_EQ(d1, d0) << "segment " << k;
    EXPECT_EQ(r.segment_factor[k], 1.0);
  }
  // The new duration is T' = ceil(|dq| / vmax) ns, so T' is in [|dq|/vmax, |dq|/vmax + 1 ns):
  // the velocity |dq| / T' is at most the limit and below it by less than 1 ns / T' (relative),
  // plus the rounding of the division and of T' * 1e-9 (2 ulps).
  const double v = after.segmentVelocity(kFast, kFastJoint);
  const double T = after.segmentDuration_s(kFast);
  EXPECT_LE(v, lim[kFastJoint].max_velocity);
  EXPECT_LE((lim[kFastJoint].max_velocity - v) / lim[kFastJoint].max_velocity, 1e-9 / T + 2 * kEps);
  // The program is longer by (factor - 1) x that segment, to 1 ns.
  const double expected_ns = static_cast<double>(before.time_ns.back()) +
                             (kFactor - 1.0) * static_cast<double>(kSegment_ns);
  EXPECT_LE(std::abs(static_cast<double>(after.time_ns.back()) - expected_ns), 1.0);
  EXPECT_EQ(r.velocity_segments, 1u);
  EXPECT_EQ(r.acceleration_passes, 0u);
  EXPECT_NEAR(r.segment_factor[kFast], kFactor, 1e-9 / 0.1);  // 1 ns over the old 0.1 s
  EXPECT_EQ(r.duration_before_s, before.duration_s());
  EXPECT_EQ(r.duration_after_s, after.duration_s());
  EXPECT_TRUE(withinLimits(checkProgramLimits(after, lim)));
}

// ceil(|dq| / vmax) ns can leave the velocity 1 ulp above the limit as segmentVelocity()
// computes it (this pair was found by searching): the segment then gets 1 ns more.
TEST(Retiming, AVelocityOneUlpAboveTheLimitAfterRoundingGetsOneNanosecondMore) {
  const double dq = 0.18100475801976362, vmax = 0.9659279062837386;
  const std::int64_t ceil_ns = 187389511;  // ceil(dq / vmax * 1e9)
  ASSERT_EQ(std::ceil(dq / vmax * 1e9), static_cast<double>(ceil_ns));
  JointProgram p = makeProgram(1, 1, [&](std::size_t k, std::size_t) { return k == 1 ? dq : 0.0; });
  p.time_ns[1] = ceil_ns;
  ASSERT_GT(p.segmentVelocity(0, 0), vmax);  // the rounding case is real
  p.time_ns[1] = kSegment_ns;
  const RetimedProgram r = retimeProgram(p, limits(1, vmax));
  EXPECT_EQ(r.program.time_ns[1], ceil_ns + 1);
  EXPECT_LE(r.program.segmentVelocity(0, 0), vmax);
}

TEST(Retiming, AProgramWithinItsLimitsIsReturnedUnchanged) {
  const JointProgram before = oneFastSegment();
  const std::vector<ProgramJointLimit> lim = limits(3, 2.6, 1e3);
  ASSERT_TRUE(withinLimits(checkProgramLimits(before, lim)));
  const RetimedProgram r = retimeProgram(before, lim);
  EXPECT_EQ(r.program.time_ns, before.time_ns);
  EXPECT_EQ(r.program.q, before.q);
  EXPECT_EQ(r.segment_factor, std::vector<double>(before.numSegments(), 1.0));
  EXPECT_EQ(r.velocity_segments, 0u);
  EXPECT_EQ(r.acceleration_passes, 0u);
}

TEST(LimitCheck, ReportsCountWorstRatioIndexLineAndTimeOfAKnownExcess) {
  const JointProgram p = oneFastSegment();
  const std::vector<JointLimitCheck> c = checkProgramLimits(p, limits(3, 1.0));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_FALSE(withinLimits(c));
  EXPECT_EQ(c[1].joint, "j1");
  EXPECT_EQ(c[1].velocity.count, 1u);
  EXPECT_EQ(c[1].velocity.worst_index, kFast);
  EXPECT_EQ(c[1].velocity.worst_value, p.segmentVelocity(kFast, kFastJoint));
  EXPECT_NEAR(c[1].velocity.worst_ratio, kFactor, 8 * kEps * kFactor);  // a few roundings of q
  EXPECT_EQ(c[1].velocity.worst_source_line, p.source_line[kFast]);
  EXPECT_EQ(c[1].velocity.worst_source_time_s, p.source_time_s[kFast]);
  for (std::size_t j : {0u, 2u}) {  // 0.4 of the limit: the margin, no excess
    EXPECT_EQ(c[j].velocity.count, 0u);
    EXPECT_NEAR(c[j].velocity.worst_ratio, 0.4, 1e-12);
    EXPECT_EQ(c[j].acceleration.count, 0u);  // no acceleration limit: all zero
    EXPECT_EQ(c[j].acceleration.worst_ratio, 0.0);
  }
}

// Joint 0 rests, steps 0.1 rad on segment 5 (1 rad/s over 0.1 s), rests again: 10 rad/s^2 at
// points 5 and 6. At 2.5 rad/s^2 (r = 4) both points are fixed on their fast side, segment 5:
// with it f times longer, a = (1 / f) / (0.1 (1 + f) / 2) = 20 / (f (1 + f)) rad/s^2, at the
// limit less the slack for f (1 + f) = 8 (1 + slack)^2. Slowing segments 4..6 by sqrt(4) = 2
// instead would add 0.3 s, not 0.137 s; nothing else changes.
TEST(Retiming, AnAccelerationExcessIsFixedOnItsFastSideOnly) {
  const JointProgram before =
      makeProgram(2, 12, [](std::size_t k, std::size_t j) { return j == 0 && k > 5 ? 0.1 : 0.0; });
  const std::vector<ProgramJointLimit> lim = limits(2, 2.0, 2.5);
  const std::vector<JointLimitCheck> c = checkProgramLimits(before, lim);
  EXPECT_EQ(c[0].acceleration.count, 2u);
  EXPECT_NEAR(c[0].acceleration.worst_ratio, 4.0, 1e-12);
  const RetimedProgram r = retimeProgram(before, lim);
  EXPECT_TRUE(withinLimits(checkProgramLimits(r.program, lim)));
  EXPECT_EQ(r.program.q, before.q);
  const double s2 = (1.0 + kAccelerationSlack) * (1.0 + kAccelerationSlack);
  const double f = (-1.0 + std::sqrt(1.0 + 32.0 * s2)) / 2.0;
  for (std::size_t k = 0; k < before.numSegments(); ++k) {
    const std::int64_t d0 = before.time_ns[k + 1] - before.time_ns[k];
    const std::int64_t d1 = r.program.time_ns[k + 1] - r.program.time_ns[k];
    if (k == 5) {
      // The smallest whole ns at or below the target: within 1 ns of f d0.
      EXPECT_NEAR(static_cast<double>(d1), f * static_cast<double>(d0), 1.0) << k;
    } else {
      EXPECT_EQ(d1, d0) << k;
    }
  }
  EXPECT_EQ(r.acceleration_passes, 1u);
}

// A plateau of 1 rad/s over segments 4..8 between rests: slowing next to its ends raises the
// velocity step one point further in, so the pass iterates; it ends within every limit, with
// the segments far from the plateau untouched and the path identical.
TEST(Retiming, TheAccelerationPassIteratesUntilNoPointExceedsAndKeepsVelocities) {
  const JointProgram before = makeProgram(2, 14, [](std::size_t k, std::size_t j) {
    const double steps =
        static_cast<double>(std::min<std::size_t>(std::max<std::size_t>(k, 4), 9) - 4);
    return j == 0 ? 0.1 * steps : 0.01 * static_cast<double>(k);
  });
  const std::vector<ProgramJointLimit> lim = limits(2, 1.5, 3.0);
  ASSERT_TRUE(withinLimits({checkProgramLimits(before, lim)[1]}));
  ASSERT_GT(checkProgramLimits(before, lim)[0].acceleration.count, 0u);
  const RetimedProgram r = retimeProgram(before, lim);
  const std::vector<JointLimitCheck> c = checkProgramLimits(r.program, lim);
  EXPECT_TRUE(withinLimits(c));
  EXPECT_LE(c[0].velocity.worst_ratio, 1.0);
  EXPECT_GT(r.acceleration_passes, 1u);
  EXPECT_EQ(r.program.q, before.q);
  for (std::size_t k : {0u, 1u, 12u, 13u}) {
    EXPECT_EQ(r.program.time_ns[k + 1] - r.program.time_ns[k], kSegment_ns) << k;
  }
  for (double f : r.segment_factor) EXPECT_GE(f, 1.0);
}

TEST(LimitCheck, LimitsThatAreNotPositiveAndFiniteOrDoNotFitTheProgramAreRefused) {
  const JointProgram p = oneFastSegment();
  for (double bad : {0.0, -1.0, double(INFINITY), double(NAN)}) {
    std::vector<ProgramJointLimit> l = limits(3, 1.0);
    l[2].max_velocity = bad;
    EXPECT_THROW(checkProgramLimits(p, l), std::invalid_argument) << bad;
    EXPECT_THROW(retimeProgram(p, l), std::invalid_argument) << bad;
    l = limits(3, 1.0, bad);
    if (bad != 0.0) {
      EXPECT_THROW(retimeProgram(p, l), std::invalid_argument) << bad;
    }
  }
  EXPECT_THROW(retimeProgram(p, limits(2, 1.0)), std::invalid_argument);
}

TEST(Retiming, AProgramThatWouldBecomeLongerThanTheBoundIsRefusedNamingTheJoint) {
  const JointProgram p = oneFastSegment();
  std::vector<ProgramJointLimit> lim = limits(3, 1.0);
  lim[kFastJoint].max_velocity = 1e-12;  // 0.25 rad at 1e-12 rad/s: 2.5e11 s
  try {
    retimeProgram(p, lim);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("joint j1 (velocity limit 1e-12"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("longer than 1e+06 s"), std::string::npos) << e.what();
  }
}

// A run of 2000 segments of 1 ms at 1 rad/s from rest to rest (2000 rad/s^2 at both ends),
// limited to 10 rad/s^2: the start and the stop each need a ramp over many segments. Fixing a
// ramp on its fast side keeps the rest of the run at speed: the program lasts about what a
// 10 rad/s^2 trapezoid at 1 rad/s over 2 rad needs (2 + 1/10 s), far from the 52 s that
// slowing both sides gave (each fix made the slow side slower, so the ramp crawled). The
// alternating sweeps carry a ramp along the run within one sweep: few sweeps.
TEST(Retiming, ARunFromRestToRestIsRampedOnItsFastSides) {
  constexpr std::size_t kSegments = 2000;
  JointProgram p;
  p.joint_names = {"j0"};
  for (std::size_t k = 0; k <= kSegments; ++k) {
    p.time_ns.push_back(static_cast<std::int64_t>(k) * 1'000'000);
    p.q.push_back(1e-3 * static_cast<double>(k));
    p.source_time_s.push_back(1e-3 * static_cast<double>(k));
    p.source_line.push_back(k + 2);
  }
  const std::vector<ProgramJointLimit> lim = limits(1, 2.0, 10.0);
  ASSERT_GT(checkProgramLimits(p, lim)[0].acceleration.count, 0u);
  const RetimedProgram r = retimeProgram(p, lim);
  EXPECT_TRUE(withinLimits(checkProgramLimits(r.program, lim)));
  EXPECT_EQ(r.program.q, p.q);
  // The trapezoid's 2.1 s; the discrete ramps are coarser than a continuous one: allow 10 %.
  EXPECT_LT(r.duration_after_s, 1.1 * (2.0 + 1.0 / 10.0));
  EXPECT_LE(r.acceleration_passes, kJacobiSweeps + 4);
}

// A SCARA replay's waypoints (haptictwin-batch, waypoint-tolerance 1e-3, of the recorded
// session) whose acceleration pass, aiming exactly at the limit, crept at 1 + 5e-8 of it for
// kMaxAccelerationPasses sweeps: two neighbouring points re-raised each other by a few ns per
// sweep. With kAccelerationSlack it ends within every limit in a few sweeps.
TEST(Retiming, NeighbouringPointsAtTheirLimitsDoNotCreep) {
  const RobotModel model = loadBuiltinModel("scara");
  const JointSamples samples =
      readJointSamples(test::testDataPath("scara_replay_waypoints.csv"), model);
  const JointProgram p = makeJointProgram(samples, 0.0);
  ASSERT_EQ(p.numPoints(), samples.numRows());
  std::vector<ProgramJointLimit> lim;
  const double amax[] = {20.0, 30.0, 5.0, 100.0};  // rad/s^2, m/s^2 for scara_joint3
  for (std::size_t j = 0; j < model.getJoints().size(); ++j) {
    lim.push_back({model.getJoints()[j].name, j == 0 ? 3.0 : model.getJoints()[j].velocity_limit,
                   amax[j], "test", "test", ""});
  }
  ASSERT_GT(checkProgramLimits(p, lim)[1].acceleration.count, 0u);
  const RetimedProgram r = retimeProgram(p, lim);
  EXPECT_TRUE(withinLimits(checkProgramLimits(r.program, lim)));
  EXPECT_LE(r.acceleration_passes, kJacobiSweeps);
}

}  // namespace
}  // namespace haptictwin
