// The force/torque conditioning in front of the twin: tare, rate-independent low-pass, radial
// deadband, saturation, and rejection of glitches with a bounded hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "haptictwin/errors.hpp"
#include "haptictwin/node/sensor_conditioner.hpp"

namespace haptictwin {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Vector6d wrench(double fx, double fy, double fz, double mx, double my, double mz) {
  Vector6d w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

// Only the stage under test active: no tare, no filter, no deadband.
SensorConditioningParameters plainParameters() {
  SensorConditioningParameters p;
  p.tare_duration_s = 0.0;
  p.cutoff_hz = 0.0;
  p.deadband_N = 0.0;
  p.deadband_Nm = 0.0;
  return p;
}

// Feeds `reading` until the tare completes; returns the number of readings it took.
int runTare(SensorConditioner& sc, double dt_s, const Vector6d& reading, int max_readings) {
  int n = 0;
  while (sc.getStatus() == SensorStatus::kTaring && n < max_readings) {
    sc.update(dt_s, reading);
    EXPECT_TRUE(sc.getOutput().isZero(0.0)) << "output must be zero while taring";
    ++n;
  }
  return n;
}

TEST(SensorConditioner, TareRemovesConstantBiasExactlyAndTheArmDoesNotDrift) {
  SensorConditioningParameters p;
  p.deadband_N = 0.0;  // no deadband to hide a residual bias
  p.deadband_Nm = 0.0;
  SensorConditioner sc(p);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kTaring);
  EXPECT_FALSE(sc.isTared());
  const Vector6d bias = wrench(3.1, -2.7, 5.3, 0.11, 0.23, -0.37);
  const double dt = 1e-3;
  const int n = runTare(sc, dt, bias, 10000);
  EXPECT_NEAR(n * dt, p.tare_duration_s, 1.5 * dt);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
  EXPECT_TRUE(sc.isTared());
  EXPECT_EQ(sc.getBias(), bias);  // exactly
  EXPECT_EQ(sc.getNumTareRestarts(), 0u);

  // At rest for 10 s: the output stays exactly zero (no drift, nothing accumulates).
  for (int i = 0; i < 10000; ++i) {
    ASSERT_TRUE(sc.update(dt, bias).isZero(0.0)) << "at reading " << i;
  }
  // A push on top of the bias comes out without the bias, once the filter has settled.
  const Vector6d push = wrench(10.0, 0.0, -4.0, 0.0, 0.5, 0.0);
  for (int i = 0; i < 1000; ++i) sc.update(dt, bias + push);
  EXPECT_TRUE(sc.getOutput().isApprox(push, 1e-9)) << sc.getOutput().transpose();
}

TEST(SensorConditioner, TareAveragesNoise) {
  SensorConditioningParameters p;
  SensorConditioner sc(p);
  const Vector6d bias = wrench(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
  const Vector6d noise = wrench(0.4, -0.3, 0.2, 0.04, -0.03, 0.02);
  for (int i = 0; i < 1000 && !sc.isTared(); ++i) {
    sc.update(1e-3, bias + ((i % 2) ? noise : Vector6d(-noise)));
  }
  ASSERT_TRUE(sc.isTared());
  EXPECT_TRUE(sc.getBias().isApprox(bias, 1e-2)) << sc.getBias().transpose();
  EXPECT_EQ(sc.getNumTareRestarts(), 0u);  // noise within the spread is not motion
}

TEST(SensorConditioner, TareRestartsWhenTheHandleMoves) {
  SensorConditioningParameters p;
  SensorConditioner sc(p);
  const double dt = 1e-3;
  const Vector6d rest = wrench(1.0, 1.0, 1.0, 0.0, 0.0, 0.0);
  for (int i = 0; i < 200; ++i) sc.update(dt, rest);
  ASSERT_EQ(sc.getStatus(), SensorStatus::kTaring);
  // Someone leans on the handle: fy moves by 5 N > tare_max_spread_N.
  const Vector6d leaning = rest + wrench(0.0, 5.0, 0.0, 0.0, 0.0, 0.0);
  const int n = runTare(sc, dt, leaning, 10000);
  EXPECT_EQ(sc.getNumTareRestarts(), 1u);
  // The window restarted at the move: a full tare_duration_s more.
  EXPECT_NEAR(n * dt, p.tare_duration_s, 1.5 * dt);
  EXPECT_EQ(sc.getBias(), leaning);  // nothing of the earlier window is left in it

  // A moment change alone beyond tare_max_spread_Nm restarts it too.
  sc.startTare();
  for (int i = 0; i < 100; ++i) sc.update(dt, rest);
  sc.update(dt, rest + wrench(0.0, 0.0, 0.0, 0.0, 0.0, 0.3));
  EXPECT_EQ(sc.getNumTareRestarts(), 2u);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kTaring);
}

TEST(SensorConditioner, TareDisabledMeansZeroBiasAndOkAtOnce) {
  SensorConditioner sc(plainParameters());
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
  EXPECT_TRUE(sc.isTared());
  const Vector6d w = wrench(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
  EXPECT_EQ(sc.update(1e-3, w), w);
  EXPECT_TRUE(sc.getBias().isZero(0.0));
  sc.startTare();
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
}

TEST(SensorConditioner, RejectedReadingsDoNotEnterTheTare) {
  SensorConditioningParameters p;
  SensorConditioner sc(p);
  const Vector6d bias = wrench(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  for (int i = 0; i < 100; ++i) sc.update(1e-3, bias);
  sc.update(1e-3, wrench(kNaN, 0, 0, 0, 0, 0));
  sc.update(1e-3, wrench(5000.0, 0, 0, 0, 0, 0));
  EXPECT_EQ(sc.getStatus(), SensorStatus::kTaring);
  runTare(sc, 1e-3, bias, 10000);
  EXPECT_EQ(sc.getBias(), bias);
  EXPECT_EQ(sc.getNumTareRestarts(), 0u);
  EXPECT_EQ(sc.getNumRejectedNotFinite(), 1u);
  EXPECT_EQ(sc.getNumRejectedAbsurd(), 1u);
}

// First-order step response: 1 - exp(-1) of the step after 1 / (2 pi fc), at any loop rate.
double timeToReach63Percent(double dt_s, double cutoff_hz) {
  SensorConditioningParameters p = plainParameters();
  p.cutoff_hz = cutoff_hz;
  SensorConditioner sc(p);
  const double step = 10.0;
  const double target = step * (1.0 - std::exp(-1.0));
  for (int i = 1; i < 100000; ++i) {
    if (sc.update(dt_s, wrench(step, 0, 0, 0, 0, 0))[0] >= target) return i * dt_s;
  }
  return kInf;
}

TEST(SensorConditioner, FilterTimeConstantIsIndependentOfTheLoopRate) {
  const double fc = 10.0;
  const double time_constant = 1.0 / (2.0 * M_PI * fc);
  for (double dt : {1e-3, 4e-3}) {
    const double t = timeToReach63Percent(dt, fc);
    EXPECT_GE(t, time_constant - 1e-12) << "dt " << dt;
    EXPECT_LE(t, time_constant + dt) << "dt " << dt;
  }
  // At a time both rates sample, both outputs equal the continuous response.
  for (double dt : {1e-3, 4e-3}) {
    SensorConditioningParameters p = plainParameters();
    p.cutoff_hz = fc;
    SensorConditioner sc(p);
    const int n = static_cast<int>(std::lround(0.02 / dt));
    for (int i = 0; i < n; ++i) sc.update(dt, wrench(0, 0, 0, 0, 0, 1.0));
    EXPECT_NEAR(sc.getOutput()[5], 1.0 - std::exp(-2.0 * M_PI * fc * 0.02), 1e-12) << "dt " << dt;
  }
}

TEST(SensorConditioner, FilterUsesTheTimeSinceTheLastAcceptedReading) {
  // Every other reading lost: the response must still follow the same time constant.
  const double fc = 10.0, dt = 1e-3;
  SensorConditioningParameters p = plainParameters();
  p.cutoff_hz = fc;
  SensorConditioner sc(p);
  for (int i = 0; i < 20; ++i) {
    sc.update(dt, wrench(i % 2 ? 1.0 : kNaN, 0, 0, 0, 0, 0));
  }
  EXPECT_NEAR(sc.getOutput()[0], 1.0 - std::exp(-2.0 * M_PI * fc * 0.02), 1e-12);
}

TEST(SensorConditioner, DeadbandIsZeroInsideAndContinuousAtTheThreshold) {
  SensorConditioningParameters p = plainParameters();
  p.deadband_N = 0.5;
  p.deadband_Nm = 0.05;
  SensorConditioner sc(p);
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, -2.0, 2.0).normalized();
  Vector6d w = Vector6d::Zero();
  // Inside: exactly zero.
  for (double mag : {0.0, 0.1, 0.49}) {
    w.head<3>() = mag * dir;
    w.tail<3>() = 0.1 * mag * dir;
    EXPECT_TRUE(sc.update(1e-3, w).isZero(0.0)) << "magnitude " << mag;
  }
  // At the threshold (along an axis, so the magnitude is exact): still zero.
  w << 0.0, 0.0, -0.5, 0.0, 0.05, 0.0;
  EXPECT_TRUE(sc.update(1e-3, w).isZero(0.0));
  // Just above: tiny output, no jump; magnitude reduced by the deadband, direction kept.
  double prev = 0.0;
  for (double mag = 0.5; mag < 2.0; mag += 1e-3) {
    w.head<3>() = mag * dir;
    w.tail<3>().setZero();
    const Eigen::Vector3d f = sc.update(1e-3, w).head<3>();
    EXPECT_NEAR(f.norm(), std::max(0.0, mag - 0.5), 1e-12);
    EXPECT_LE(std::abs(f.norm() - prev), 1e-3 + 1e-12) << "jump at " << mag;
    if (f.norm() > 0.0) {
      EXPECT_TRUE(f.normalized().isApprox(dir, 1e-12));
    }
    prev = f.norm();
  }
  // Force and moment are separate: a large force does not open the moment's deadband.
  w << 20.0, 0.0, 0.0, 0.04, 0.0, 0.0;
  sc.update(1e-3, w);
  EXPECT_NEAR(sc.getOutput()[0], 19.5, 1e-12);
  EXPECT_EQ(sc.getOutput()[3], 0.0);
  w << 0.2, 0.0, 0.0, 0.0, 0.0, 1.05;
  sc.update(1e-3, w);
  EXPECT_EQ(sc.getOutput()[0], 0.0);
  EXPECT_NEAR(sc.getOutput()[5], 1.0, 1e-12);
}

TEST(SensorConditioner, SaturationKeepsTheDirectionAndIsCounted) {
  SensorConditioningParameters p = plainParameters();
  SensorConditioner sc(p);
  const Eigen::Vector3d dir_f = Eigen::Vector3d(1.0, 2.0, -2.0) / 3.0;
  const Eigen::Vector3d dir_m = Eigen::Vector3d(0.0, -0.6, 0.8);
  Vector6d w;
  w << 300.0 * dir_f, 5.0 * dir_m;
  sc.update(1e-3, w);
  EXPECT_NEAR(sc.getOutput().head<3>().norm(), p.max_force_N, 1e-12);
  EXPECT_TRUE(sc.getOutput().head<3>().normalized().isApprox(dir_f, 1e-12));
  EXPECT_TRUE(sc.getOutput().tail<3>().isApprox(5.0 * dir_m, 1e-12));  // moment untouched
  EXPECT_EQ(sc.getNumSaturated(), 1u);

  w << 10.0 * dir_f, 40.0 * dir_m;
  sc.update(1e-3, w);
  EXPECT_NEAR(sc.getOutput().tail<3>().norm(), p.max_moment_Nm, 1e-12);
  EXPECT_TRUE(sc.getOutput().tail<3>().normalized().isApprox(dir_m, 1e-12));
  EXPECT_EQ(sc.getNumSaturated(), 2u);

  w << 300.0 * dir_f, 40.0 * dir_m;  // both in one cycle: one count
  sc.update(1e-3, w);
  EXPECT_EQ(sc.getNumSaturated(), 3u);
  w << 10.0 * dir_f, 5.0 * dir_m;
  sc.update(1e-3, w);
  EXPECT_EQ(sc.getNumSaturated(), 3u);
}

TEST(SensorConditioner, GlitchesAreRejectedHeldThenExpiredAndRecovery) {
  SensorConditioningParameters p = plainParameters();
  p.cutoff_hz = 50.0;
  SensorConditioner sc(p);
  const double dt = 1e-3;
  const Vector6d w = wrench(10.0, 0.0, 0.0, 0.0, 1.0, 0.0);
  for (int i = 0; i < 1000; ++i) sc.update(dt, w);
  const Vector6d good = sc.getOutput();
  ASSERT_TRUE(good.isApprox(w, 1e-9));

  const Vector6d bad[] = {wrench(kNaN, 0, 0, 0, 0, 0), wrench(0, 0, 0, 0, kInf, 0),
                          wrench(0, 0, 1001.0, 0, 0, 0), wrench(0, 0, 0, -101.0, 0, 0),
                          wrench(0, 0, 0, 0, 0, -kInf)};
  // max_hold_s = 0.02 s at 1 ms: 19 bad readings are held, the output unchanged.
  for (int i = 0; i < 19; ++i) {
    sc.update(dt, bad[i % 5]);
    ASSERT_EQ(sc.getStatus(), SensorStatus::kHeld) << "bad reading " << i;
    ASSERT_EQ(sc.getOutput(), good);
  }
  EXPECT_NEAR(sc.getHeldFor_s(), 0.019, 1e-12);
  for (int i = 19; i < 25; ++i) sc.update(dt, bad[i % 5]);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kExpired);
  EXPECT_TRUE(sc.getOutput().isZero(0.0));
  EXPECT_EQ(sc.getNumRejectedNotFinite(), 15u);  // 3 of every 5
  EXPECT_EQ(sc.getNumRejectedAbsurd(), 10u);

  // The next good reading recovers at once. The gap (26 ms) spans 8 filter time constants, so the
  // output is essentially the new reading, not the value from before the outage.
  const Vector6d w2 = wrench(-4.0, 3.0, 0.0, 0.2, 0.0, 0.0);
  sc.update(dt, w2);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
  EXPECT_EQ(sc.getHeldFor_s(), 0.0);
  const double alpha = 1.0 - std::exp(-2.0 * M_PI * p.cutoff_hz * 0.026);
  EXPECT_TRUE(sc.getOutput().isApprox(w + alpha * (w2 - w), 1e-9)) << sc.getOutput().transpose();
  for (int i = 0; i < 1000; ++i) sc.update(dt, w2);

  // A single glitch is held and does not enter the filter.
  sc.update(dt, bad[0]);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kHeld);
  sc.update(dt, w2);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
  EXPECT_TRUE(sc.getOutput().isApprox(w2, 1e-9));
}

TEST(SensorConditioner, ZeroHoldExpiresOnTheFirstBadReading) {
  SensorConditioningParameters p = plainParameters();
  p.max_hold_s = 0.0;
  SensorConditioner sc(p);
  sc.update(1e-3, wrench(5, 0, 0, 0, 0, 0));
  sc.update(1e-3, wrench(kNaN, 0, 0, 0, 0, 0));
  EXPECT_EQ(sc.getStatus(), SensorStatus::kExpired);
  EXPECT_TRUE(sc.getOutput().isZero(0.0));
}

TEST(SensorConditioner, BadDtDoesNotPoisonTheFilter) {
  SensorConditioningParameters p = plainParameters();
  p.cutoff_hz = 20.0;
  SensorConditioner sc(p);
  const Vector6d w = wrench(0.0, 8.0, 0.0, 0.0, 0.0, 0.5);
  for (int i = 0; i < 1000; ++i) sc.update(1e-3, w);
  const Vector6d good = sc.getOutput();
  // dt = 0 would give alpha = 0 harmlessly, but -dt gives alpha < 0 and NaN gives NaN forever.
  const Vector6d spike = wrench(0.0, -500.0, 0.0, 0.0, 0.0, 0.0);
  for (double dt : {0.0, -1e-3, kNaN, kInf, -kInf}) {
    sc.update(dt, spike);
    EXPECT_EQ(sc.getStatus(), SensorStatus::kHeld) << "dt " << dt;
    EXPECT_EQ(sc.getOutput(), good) << "dt " << dt;
  }
  EXPECT_EQ(sc.getNumBadDt(), 5u);
  EXPECT_EQ(sc.getNumRejectedNotFinite(), 0u);
  EXPECT_EQ(sc.getNumRejectedAbsurd(), 0u);
  // Each bad dt counted as one loop period towards the hold.
  EXPECT_NEAR(sc.getHeldFor_s(), 5e-3, 1e-12);
  sc.update(1e-3, w);
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
  EXPECT_TRUE(sc.getOutput().isApprox(w, 1e-9)) << sc.getOutput().transpose();
  // A bad dt with a NaN reading is counted once, as a bad dt.
  sc.update(kNaN, wrench(kNaN, 0, 0, 0, 0, 0));
  EXPECT_EQ(sc.getNumBadDt(), 6u);
  EXPECT_EQ(sc.getNumRejectedNotFinite(), 0u);
}

TEST(SensorConditioner, BadDtBeforeAnyPeriodIsKnownExpires) {
  SensorConditioner sc(plainParameters());
  sc.update(0.0, wrench(1, 0, 0, 0, 0, 0));
  EXPECT_EQ(sc.getStatus(), SensorStatus::kExpired);
  EXPECT_TRUE(sc.getOutput().isZero(0.0));
  sc.update(1e-3, wrench(1, 0, 0, 0, 0, 0));
  EXPECT_EQ(sc.getStatus(), SensorStatus::kOk);
  EXPECT_EQ(sc.getOutput()[0], 1.0);
}

TEST(SensorConditioner, ResetClearsCountersAndRestartsTheTare) {
  SensorConditioner sc(SensorConditioningParameters{});
  sc.update(1e-3, wrench(kNaN, 0, 0, 0, 0, 0));
  sc.update(0.0, wrench(0, 0, 0, 0, 0, 0));
  runTare(sc, 1e-3, wrench(1, 0, 0, 0, 0, 0), 10000);
  ASSERT_TRUE(sc.isTared());
  sc.reset();
  EXPECT_EQ(sc.getStatus(), SensorStatus::kTaring);
  EXPECT_TRUE(sc.getBias().isZero(0.0));
  EXPECT_EQ(sc.getNumRejectedNotFinite(), 0u);
  EXPECT_EQ(sc.getNumBadDt(), 0u);
}

TEST(SensorConditioner, StatusNames) {
  EXPECT_STREQ(toString(SensorStatus::kTaring), "taring");
  EXPECT_STREQ(toString(SensorStatus::kOk), "ok");
  EXPECT_STREQ(toString(SensorStatus::kHeld), "held");
  EXPECT_STREQ(toString(SensorStatus::kExpired), "expired");
}

void expectRejected(SensorConditioningParameters p, const std::string& field) {
  try {
    SensorConditioner sc(p);
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(SensorConditioner, ValidationNamesTheField) {
  EXPECT_NO_THROW(SensorConditioningParameters{}.validate());
  SensorConditioningParameters p;
  p.tare_duration_s = -0.1;
  expectRejected(p, "tare_duration_s");
  p = {};
  p.tare_max_spread_N = 0.0;
  expectRejected(p, "tare_max_spread_N");
  p = {};
  p.tare_max_spread_Nm = kNaN;
  expectRejected(p, "tare_max_spread_Nm");
  p = {};
  p.cutoff_hz = -1.0;
  expectRejected(p, "cutoff_hz");
  p = {};
  p.cutoff_hz = kInf;
  expectRejected(p, "cutoff_hz");
  p = {};
  p.deadband_N = kNaN;
  expectRejected(p, "deadband_N");
  p = {};
  p.deadband_Nm = -0.01;
  expectRejected(p, "deadband_Nm");
  p = {};
  p.deadband_N = 200.0;
  expectRejected(p, "deadband_N");
  p = {};
  p.max_force_N = 0.0;
  expectRejected(p, "max_force_N");
  p = {};
  p.max_moment_Nm = kInf;
  expectRejected(p, "max_moment_Nm");
  p = {};
  p.reject_force_N = p.max_force_N;
  expectRejected(p, "reject_force_N");
  p = {};
  p.reject_moment_Nm = 10.0;
  expectRejected(p, "reject_moment_Nm");
  p = {};
  p.max_hold_s = -1e-3;
  expectRejected(p, "max_hold_s");
  // The message carries the value too.
  p = {};
  p.cutoff_hz = -3.5;
  try {
    p.validate();
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("-3.5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace haptictwin

namespace haptictwin {
namespace {

// A relation error shows both values as given: rounded to 6 digits, "1000.0001 must be above
// 1000.0004" read "1000 must be above 1000", which contradicts itself.
TEST(SensorConditioningParameters, ARelationErrorShowsBothValuesExactly) {
  SensorConditioningParameters p;
  p.max_force_N = 1000.0004;
  p.reject_force_N = 1000.0001;
  try {
    p.validate();
    FAIL() << "reject below saturation was accepted";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1000.0001 N"), std::string::npos) << what;
    EXPECT_NE(what.find("1000.0004 N"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace haptictwin
