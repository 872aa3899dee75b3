// The wrench's sign (wrench_sign.hpp): a sensor that reports the reaction, declared with
// --sensor-reports reaction, is negated by the node at one place, right after the poll, so the
// twin moves the way the operator pushes and everything recorded (raw column, tare, wrench log)
// is in the applied convention.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include <unistd.h>

#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/haptic_node.hpp"
#include "haptictwin/node/session_writer.hpp"
#include "haptictwin/node/simulated_haptic_device.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "test_support.hpp"

namespace haptictwin {
namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 kHz
constexpr double kDt = 1e-3;
constexpr double kPush_N = 10.0;  // along +x of H, applied by the operator

std::shared_ptr<const RobotModel> panda() {
  static auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  return model;
}

Twin makePandaTwin() {
  return Twin(panda(), TwinParameters{}, TwinPlacement{},
              getHomeConfiguration(getBuiltinModel("panda"), *panda()));
}

// A haptic robot that follows its setpoint exactly and whose sensor reads the hand's push (from
// the first rendering cycle on) plus a constant bias, both in the sensor's own convention.
class PushDevice final : public HapticDevice {
 public:
  PushDevice(const Eigen::Isometry3d& X_HF, SensorReports reports, const Vector6d& bias)
      : X_HF_(X_HF), reports_(reports), bias_(bias) {}
  const char* getName() const override { return "push"; }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override {
    Vector6d applied = Vector6d::Zero();
    if (rendering_) applied[0] = kPush_N;
    reading.fresh = reading.valid = true;
    reading.t_ns = now_ns;
    reading.wrench_F_H = asReported(reports_, applied) + bias_;
    reading.X_HF = X_HF_;
    reading.flags = kDeviceReady;
  }
  void send(std::int64_t, const DeviceCommand& command) noexcept override {
    if (command.state != NodeState::kConnecting) X_HF_ = command.X_HF_setpoint;
    rendering_ = command.state == NodeState::kRendering;
  }
  DeviceLinkStats getLinkStats() const override { return {}; }

 private:
  Eigen::Isometry3d X_HF_;
  SensorReports reports_;
  Vector6d bias_;
  bool rendering_ = false;
};

struct PushRun {
  double dx_m = 0.0;             // how far E moved along x of R (= H here) while rendering
  double raw_x_N = 0.0;          // the recorded raw reading's f_x in the last cycle
  double conditioned_x_N = 0.0;  // the conditioned f_x the twin received in the last cycle
  Vector6d bias = Vector6d::Zero();
};

// A reaction sensor (bias b in its own convention) pushed along +x for 1 s of rendering, with
// the node told `node_reports`.
PushRun pushWithReactionSensor(SensorReports node_reports, const Vector6d& sensor_bias) {
  Twin twin = makePandaTwin();
  PushDevice device(twin.getX_HF_setpoint(), SensorReports::kReaction, sensor_bias);
  NodeParameters params;
  params.sensor.reports = node_reports;
  SpscRing<NodeRecord> ring(1 << 12);
  HapticNode node(twin, device, params, &ring);
  std::int64_t now = 1'000'000'000;
  Eigen::Vector3d p0 = twin.getX_RE().translation();
  PushRun out;
  NodeRecord r;
  for (int k = 0; k < 5000 && node.getCounters().rendering_cycles < 1000; ++k) {
    if (node.getState() != NodeState::kRendering) p0 = twin.getX_RE().translation();
    node.cycle(now);
    now += kPeriodNs;
    while (ring.pop(r)) {
      out.raw_x_N = r.raw_F_H[0];
      out.conditioned_x_N = r.wrench_F_H[0];
    }
  }
  EXPECT_EQ(node.getCounters().rendering_cycles, 1000u);
  out.dx_m = twin.getX_RE().translation().x() - p0.x();
  out.bias = node.getConditioner().getBias();
  return out;
}

TEST(WrenchSign, AReactionSensorWithTheOptionMovesTheTwinTheWayThePushGoes) {
  const Vector6d bias = (Vector6d() << 3.0, -2.0, 1.0, 0.1, 0.0, -0.2).finished();
  const PushRun set = pushWithReactionSensor(SensorReports::kReaction, bias);
  // 10 N for 1 s moves the Panda's handle about 10 cm from home (9.6 cm measured); 1 cm is a clear
  // move either way.
  EXPECT_GT(set.dx_m, 0.01) << "the twin moved against the push";
  // Negated on arrival: the raw column and the bias are in the applied convention.
  EXPECT_NEAR(set.raw_x_N, kPush_N - bias[0], 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(set.bias[i], -bias[i], 1e-12) << i;
  // What the twin received: the push less the deadband (the low-pass has long converged).
  EXPECT_NEAR(set.conditioned_x_N, kPush_N - NodeParameters{}.sensor.deadband_N, 1e-6);

  const PushRun unset = pushWithReactionSensor(SensorReports::kApplied, bias);
  EXPECT_LT(unset.dx_m, -0.01) << "without --sensor-reports reaction the twin moves away";
  EXPECT_NEAR(unset.raw_x_N, -kPush_N + bias[0], 1e-12);
}

TEST(WrenchSign, AReactionSensorWithTheOptionRendersExactlyAsAnAppliedOne) {
  // The simulated robot and hand of the node's own device, once with an applied sensor and once
  // with a reaction sensor and the option: the same session, bit for bit.
  auto session = [](SensorReports reports) {
    Twin twin = makePandaTwin();
    TimedPose a, b;
    b.time_s = 2.0;
    b.X_HT.translation() << 0.08, 0.05, -0.04;
    SimulatedHapticDevice device(
        SimulatedStation({}, {}, OperatorTarget::waypoints({a, b}), kDt, twin.getX_HF_setpoint()));
    device.setSensorReports(reports);
    NodeParameters params;
    params.sensor.reports = reports;
    HapticNode node(twin, device, params, nullptr);
    std::int64_t now = 1'000'000'000;
    for (int k = 0; k < 6000; ++k, now += kPeriodNs) node.cycle(now);
    EXPECT_GT(node.getCounters().rendering_cycles, 3000u);
    return twin.getQ();
  };
  const Eigen::VectorXd q_applied = session(SensorReports::kApplied);
  const Eigen::VectorXd q_reaction = session(SensorReports::kReaction);
  EXPECT_EQ(q_applied, q_reaction);
}

TEST(WrenchSign, TheRecordedWrenchLogAndRawColumnAreInTheAppliedConvention) {
  namespace fs = std::filesystem;
  const fs::path dir = test::tempDir("wrench_sign");
  const std::string csv = (dir / "push.csv").string(), log = (dir / "push.wrench.csv").string();
  Twin twin = makePandaTwin();
  PushDevice device(twin.getX_HF_setpoint(), SensorReports::kReaction, Vector6d::Zero());
  NodeParameters params;
  params.sensor.reports = SensorReports::kReaction;
  SessionWriter writer(twin, csv, log, kDt, 1 << 12);
  HapticNode node(twin, device, params, &writer.getRing());
  writer.start();
  std::int64_t now = 1'000'000'000;
  for (int k = 0; k < 5000 && node.getCounters().rendering_cycles < 500; ++k, now += kPeriodNs) {
    node.cycle(now);
  }
  ASSERT_EQ(writer.finish(), 500u);
  // The replayable log holds the push as the operator applied it: +x, never negative.
  const std::vector<TimedRow> rows = readTimedCsv(log, wrenchLogColumns());
  ASSERT_EQ(rows.size(), 500u);
  for (const TimedRow& row : rows) EXPECT_GE(row.values[0], 0.0) << "t = " << row.time_s;
  EXPECT_NEAR(rows.back().values[0], kPush_N - params.sensor.deadband_N, 1e-6);
  // The raw column (f_raw_F_H_x, the node's last six columns) too.
  std::ifstream in(csv);
  std::string line, last;
  while (std::getline(in, line)) last = line;
  const std::size_t fx_at = [&] {
    std::size_t at = last.size();
    for (int commas = 0; commas < 6; ++commas) at = last.rfind(',', at - 1);
    return at + 1;
  }();
  EXPECT_DOUBLE_EQ(std::stod(last.substr(fx_at)), kPush_N);
  fs::remove_all(dir);
}

TEST(WrenchSign, TheNegationAllocatesNothingInTheCycle) {
  Twin twin = makePandaTwin();
  PushDevice device(twin.getX_HF_setpoint(), SensorReports::kReaction, Vector6d::Zero());
  NodeParameters params;
  params.sensor.reports = SensorReports::kReaction;
  SpscRing<NodeRecord> ring(1 << 12);
  HapticNode node(twin, device, params, &ring);
  std::int64_t now = 1'000'000'000;
  NodeRecord r;
  const std::uint64_t before = getAllocationCount();
  for (int k = 0; k < 3000; ++k, now += kPeriodNs) {
    node.cycle(now);
    while (ring.pop(r)) {
    }
  }
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_GT(node.getCounters().rendering_cycles, 1000u);
  EXPECT_GT(r.raw_F_H[0], 0.0);
}

TEST(WrenchSign, SensorReportsNamesParseBackAndAnUnknownOneIsNamed) {
  for (SensorReports r : {SensorReports::kApplied, SensorReports::kReaction}) {
    EXPECT_EQ(parseSensorReports(toString(r), "--sensor-reports"), r);
  }
  try {
    parseSensorReports("negative\n", "--sensor-reports");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--sensor-reports: 'negative\\n'"), std::string::npos) << what;
    EXPECT_NE(what.find("applied"), std::string::npos) << what;
    EXPECT_NE(what.find("reaction"), std::string::npos) << what;
  }
  Vector6d w = (Vector6d() << 1, 2, 3, 4, 5, 6).finished();
  const Vector6d read = asReported(SensorReports::kReaction, w);
  EXPECT_EQ(read, -w);
  convertToApplied(SensorReports::kReaction, w);
  EXPECT_EQ(w, read);
  convertToApplied(SensorReports::kApplied, w);
  EXPECT_EQ(w, read);
}

}  // namespace
}  // namespace haptictwin
