// The node's cycle on simulated time against the in-process simulated haptic robot: start-up
// ramp, tare, rendering, watchdog freeze and resume, recording, and no allocation of ours.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <tuple>

#include "fault_engine.hpp"
#include "haptictwin/errors.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/haptic_node.hpp"
#include "haptictwin/node/simulated_haptic_device.hpp"
#include "haptictwin/sim/rotation_math.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/util/step_count.hpp"

namespace haptictwin {
namespace {

constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 kHz
constexpr double kDt = 1e-3;

std::shared_ptr<const RobotModel> panda() {
  static auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  return model;
}

/// A device that restarts on cue, in front of the simulated robot: from the next fresh sample
/// after restart() on, its samples carry a new session id and, optionally, poses in a frame
/// shifted by X_shift (the robot then follows setpoints in that frame, consistently), as a
/// bridge that restarts, or whose robot was moved, would report. Transparent until restart().
class RestartingDevice final : public HapticDevice {
 public:
  explicit RestartingDevice(SimulatedHapticDevice& inner) : inner_(inner) {}
  void restart(std::uint64_t session_id, const Eigen::Isometry3d& X_shift) {
    pending_session_ = session_id;
    pending_shift_ = X_shift;
    pending_ = true;
  }
  const char* getName() const override { return "restarting"; }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override {
    inner_.poll(now_ns, inner_reading_);
    if (inner_reading_.fresh && pending_) {
      session_id_ = pending_session_;
      X_shift_ = pending_shift_;
      pending_ = false;
    }
    if (inner_reading_.fresh) {
      reading = inner_reading_;
      reading.session_id = session_id_;
      reading.X_HF = X_shift_ * inner_reading_.X_HF;
    } else {
      reading.fresh = false;
    }
  }
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override {
    command_ = command;
    command_.X_HF_setpoint = X_shift_.inverse() * command.X_HF_setpoint;
    inner_.send(now_ns, command_);
  }
  DeviceLinkStats getLinkStats() const override { return inner_.getLinkStats(); }

 private:
  SimulatedHapticDevice& inner_;
  DeviceReading inner_reading_;
  DeviceCommand command_;
  bool pending_ = false;
  std::uint64_t session_id_ = SimulatedHapticDevice::kSessionId, pending_session_ = 0;
  Eigen::Isometry3d X_shift_ = Eigen::Isometry3d::Identity(),
                    pending_shift_ = Eigen::Isometry3d::Identity();
};

struct Rig {
  explicit Rig(const HapticRobotParameters& robot = {}, const OperatorParameters& hand_params = {},
               OperatorTarget hand = defaultHand(),
               Eigen::Vector3d start_offset = Eigen::Vector3d(0.03, -0.02, 0.02),
               NodeParameters params = {}, EngineKind engine = EngineKind::kSimbody)
      : twin(panda(), TwinParameters{}, TwinPlacement{},
             getHomeConfiguration(getBuiltinModel("panda"), *panda()), OutOfLimits::kReject,
             engine),
        device(SimulatedStation(robot, hand_params, std::move(hand), kDt,
                                offset(twin.getX_HF_setpoint(), start_offset))),
        link(device),
        ring(1 << 16),
        node(twin, link, params, &ring) {}
  /// The default scene on an engine made by the test.
  explicit Rig(std::unique_ptr<Engine> engine)
      : twin(panda(), std::move(engine), TwinPlacement{},
             getHomeConfiguration(getBuiltinModel("panda"), *panda())),
        device(
            SimulatedStation({}, {}, defaultHand(), kDt,
                             offset(twin.getX_HF_setpoint(), Eigen::Vector3d(0.03, -0.02, 0.02)))),
        link(device),
        ring(1 << 16),
        node(twin, link, NodeParameters{}, &ring) {}

  static OperatorTarget defaultHand() {
    TimedPose a, b;
    b.time_s = 2.0;
    b.X_HT.translation() << 0.08, 0.05, -0.04;  // an offset from the grip
    return OperatorTarget::waypoints({a, b});
  }
  static Eigen::Isometry3d offset(Eigen::Isometry3d X, const Eigen::Vector3d& d) {
    X.translation() += d;
    return X;
  }
  /// Runs cycles until `pred` holds or `max` cycles passed; returns the cycles run.
  template <class Pred>
  int runUntil(Pred pred, int max) {
    for (int k = 0; k < max; ++k) {
      if (pred()) return k;
      node.cycle(now);
      now += kPeriodNs;
    }
    return max;
  }
  void run(int cycles) {
    runUntil([] { return false; }, cycles);
  }

  Twin twin;
  SimulatedHapticDevice device;
  RestartingDevice link;  // between the node and the robot
  SpscRing<NodeRecord> ring;
  HapticNode node;
  std::int64_t now = 5'000'000'000;
};

TEST(HapticNode, RampsToTheTwinsPoseThenTaresThenRenders) {
  Rig rig;
  const Eigen::Isometry3d X_target = rig.twin.getX_HF_setpoint();
  EXPECT_EQ(rig.node.getState(), NodeState::kConnecting);
  rig.run(1);
  EXPECT_EQ(rig.node.getState(), NodeState::kRamping);
  // During the ramp the twin does not move, the commanded pose moves at most at the ramp's
  // speed, and rendering does not start before the robot is there.
  const double v_max = rig.node.getParameters().ramp.speed_mps;
  Eigen::Vector3d last = rig.node.getLastCommand().X_HF_setpoint.translation();
  int ramp_cycles = 0;
  while (rig.node.getState() == NodeState::kRamping && ramp_cycles < 20000) {
    rig.run(1);
    ++ramp_cycles;
    const Eigen::Vector3d p = rig.node.getLastCommand().X_HF_setpoint.translation();
    EXPECT_LE((p - last).norm(), v_max * kDt * (1 + 1e-9));
    last = p;
    EXPECT_EQ(rig.twin.getTime(), 0.0);
  }
  ASSERT_EQ(rig.node.getState(), NodeState::kTaring);
  const Eigen::Isometry3d& X_actual = rig.device.getStation().getX_HF();
  EXPECT_LE((X_actual.translation() - X_target.translation()).norm(),
            rig.node.getParameters().ramp.tolerance_m);
  // The minimum-jerk ramp over 4.1 cm at 5 cm/s peak takes 1.875 * 0.041 / 0.05 = 1.55 s; the
  // robot then needs a little longer to settle inside the tolerance.
  const double distance = std::sqrt(0.03 * 0.03 + 0.02 * 0.02 + 0.02 * 0.02);
  EXPECT_GE(ramp_cycles * kDt, 1.875 * distance / v_max - 2 * kDt);
  EXPECT_LE(ramp_cycles * kDt, 1.875 * distance / v_max + 1.0);
  rig.runUntil([&] { return rig.node.getState() != NodeState::kTaring; }, 5000);
  ASSERT_EQ(rig.node.getState(), NodeState::kRendering);
  EXPECT_NEAR(rig.node.getCounters().tare_cycles * kDt,
              rig.node.getParameters().sensor.tare_duration_s, 0.01);
  // The hand grips and pulls: the twin follows it.
  const Eigen::Vector3d p0 = rig.twin.getX_RE().translation();
  rig.run(3000);
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
  EXPECT_GT((rig.twin.getX_RE().translation() - p0).norm(), 0.05);
  EXPECT_EQ(rig.node.getCounters().rendering_cycles, 3000u);
  EXPECT_NEAR(rig.twin.getTime(), 3.0, 1e-9);
}

TEST(HapticNode, TareRemovesTheSensorBiasSoAReleasedHandleStaysPut) {
  HapticRobotParameters robot;
  robot.bias << 4.0, -3.0, 2.5, 0.3, -0.2, 0.1;
  OperatorParameters released;
  released.release_time_s = 0.0;
  // No hand at all: only the bias acts. Tared, the twin must not move; untared, it drifts.
  for (const double tare_s : {0.5, 0.0}) {
    NodeParameters params;
    params.sensor.tare_duration_s = tare_s;
    Rig rig(robot, released, Rig::defaultHand(), Eigen::Vector3d::Zero(), params);
    rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
    ASSERT_EQ(rig.node.getState(), NodeState::kRendering);
    const Eigen::Vector3d p0 = rig.twin.getX_RE().translation();
    rig.run(5000);
    const double drift = (rig.twin.getX_RE().translation() - p0).norm();
    if (tare_s > 0) {
      EXPECT_TRUE(rig.node.getConditioner().getBias().isApprox(robot.bias, 1e-12))
          << rig.node.getConditioner().getBias().transpose();
      EXPECT_LT(drift, 1e-9);
    } else {
      EXPECT_GT(drift, 0.01);  // the drift the tare prevents
    }
  }
}

TEST(HapticNode, WatchdogFreezesOnStaleDataAndResumesOnFreshData) {
  Rig rig;
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  rig.run(800);  // the hand is pulling: the twin moves
  ASSERT_GT(rig.twin.getQd().norm(), 1e-3);
  // 60 ms without samples; the watchdog trips after 20 ms.
  const std::uint64_t outage_start = rig.device.getStation().getNumSteps();
  rig.device.setOutage(outage_start, 60);
  const int to_freeze =
      rig.runUntil([&] { return rig.node.getState() == NodeState::kFrozen; }, 100);
  EXPECT_NEAR(to_freeze * kDt, rig.node.getParameters().watchdog_timeout_s, 2.5 * kDt);
  EXPECT_EQ(rig.twin.getQd().norm(), 0.0);
  const Eigen::Isometry3d held = rig.node.getLastCommand().X_HF_setpoint;
  const double t_frozen = rig.twin.getTime();
  bool held_exactly = true;
  rig.runUntil(
      [&] {
        if (rig.node.getState() == NodeState::kFrozen) {
          held_exactly = held_exactly && rig.node.getLastCommand().X_HF_setpoint.isApprox(held, 0);
        }
        return rig.node.getState() != NodeState::kFrozen;
      },
      200);
  EXPECT_TRUE(held_exactly) << "the setpoint moved while frozen";
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
  // While frozen: setpoint held, twin not stepped.
  EXPECT_EQ(rig.twin.getTime(), t_frozen + kDt);  // the one step of the resuming cycle
  EXPECT_EQ(rig.node.getCounters().watchdog_trips, 1u);
  EXPECT_EQ(rig.node.getCounters().freezes, 1u);
  EXPECT_NEAR(static_cast<double>(rig.node.getCounters().frozen_cycles), 60 - 20, 3);
  EXPECT_LE((rig.node.getLastCommand().X_HF_setpoint.translation() - held.translation()).norm(),
            rig.node.getParameters().limits.max_step_m);
}

TEST(HapticNode, AFailedTwinStepFreezesTheNodeLikeTheWatchdog) {
  auto fault = std::make_unique<test::FaultEngine>(makeSimbodyEngine(panda(), TwinParameters{}));
  test::FaultEngine& faults = *fault;
  Rig rig(std::move(fault));
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  rig.run(800);  // the hand is pulling: the twin moves
  ASSERT_GT(rig.twin.getQd().norm(), 1e-3);
  const Eigen::Isometry3d sent = rig.node.getLastCommand().X_HF_setpoint;
  faults.failNextSteps(1);
  rig.run(1);
  EXPECT_EQ(rig.node.getState(), NodeState::kFrozen);
  EXPECT_EQ(rig.twin.getLastStepStatus(), StepStatus::kEngineFailed);
  EXPECT_EQ(rig.node.getCounters().engine_failures, 1u);
  EXPECT_EQ(rig.node.getCounters().freezes, 1u);
  EXPECT_EQ(rig.node.getCounters().watchdog_trips, 0u);
  EXPECT_EQ(rig.twin.getQd().norm(), 0.0) << "frozen at rest, as by the watchdog";
  const Eigen::Isometry3d& held = rig.node.getLastCommand().X_HF_setpoint;
  EXPECT_TRUE(held.matrix().allFinite());
  EXPECT_LE((held.translation() - sent.translation()).norm(),
            rig.node.getParameters().limits.max_step_m);
  EXPECT_EQ(rig.node.getSummary().getNumFailedEngineSteps(), 1u);
  // Fresh, good data resumes rendering from rest on the next cycle.
  rig.run(1);
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
  EXPECT_EQ(rig.twin.getLastStepStatus(), StepStatus::kOk);

  // A failure that persists freezes every other cycle, and still nothing is allocated.
  faults.failNextSteps(100);
  const std::uint64_t before = getAllocationCount();
  rig.run(200);
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_EQ(rig.node.getCounters().engine_failures, 101u);
  EXPECT_TRUE(rig.node.getLastCommand().X_HF_setpoint.matrix().allFinite());
}

TEST(HapticNode, AFaultyOrSilentDeviceDuringStartUpRestartsItAndNeverEntersTheTare) {
  OperatorParameters released;
  released.release_time_s = 0.0;
  Rig rig(HapticRobotParameters{}, released);
  rig.runUntil([&] { return rig.node.getState() == NodeState::kTaring; }, 10000);
  ASSERT_EQ(rig.node.getState(), NodeState::kTaring);
  // The sensor turns faulty and reads 50 N for 0.3 s: that must not become the bias.
  Vector6d bogus = Vector6d::Zero();
  bogus[2] = 50.0;
  rig.device.setSensorFault(rig.device.getStation().getNumSteps(), 300, bogus);
  rig.run(2);
  EXPECT_EQ(rig.node.getState(), NodeState::kConnecting);
  EXPECT_EQ(rig.node.getCounters().startup_restarts, 1u);
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 20000);
  ASSERT_EQ(rig.node.getState(), NodeState::kRendering);
  EXPECT_EQ(rig.node.getConditioner().getBias().norm(), 0.0);
  // A released handle stays put: nothing of the bogus reading leaked in.
  const Eigen::Vector3d p0 = rig.twin.getX_RE().translation();
  rig.run(1000);
  EXPECT_LT((rig.twin.getX_RE().translation() - p0).norm(), 1e-12);

  // A silent device mid-ramp: back to connecting, and the new ramp starts from the robot.
  Rig again;
  again.run(200);
  ASSERT_EQ(again.node.getState(), NodeState::kRamping);
  again.device.setOutage(again.device.getStation().getNumSteps(), 100);
  again.runUntil([&] { return again.node.getState() == NodeState::kConnecting; }, 100);
  EXPECT_EQ(again.node.getState(), NodeState::kConnecting);
  again.runUntil([&] { return again.node.getState() == NodeState::kRamping; }, 200);
  EXPECT_TRUE(again.node.getLastCommand().X_HF_setpoint.translation().isApprox(
      again.device.getStation().getX_HF().translation(), 1e-3));
  again.runUntil([&] { return again.node.getState() == NodeState::kRendering; }, 20000);
  EXPECT_EQ(again.node.getState(), NodeState::kRendering);
  EXPECT_EQ(again.node.getCounters().startup_restarts, 1u);
}

// Issue 14: after a device restart the node went straight back to rendering, its setpoint
// 7.6 cm from the robot, with no new ramp and no tare. A new device session, or an actual pose
// that jumps from the setpoint, now sends the node back to connecting from any state; the new
// ramp starts exactly where the robot is and the tare runs again.
enum class Restart { kNewSession, kTranslationJump, kRotationJump };

const char* toString(Restart r) {
  static const char* const kKinds[] = {"NewSession", "TranslationJump", "RotationJump"};
  return kKinds[static_cast<int>(r)];
}
std::ostream& operator<<(std::ostream& out, Restart r) {
  return out << toString(r);
}

std::string restartCaseName(const ::testing::TestParamInfo<std::tuple<NodeState, Restart>>& p) {
  return std::string(toString(std::get<0>(p.param))) + toString(std::get<1>(p.param));
}

class HapticNodeRestart : public ::testing::TestWithParam<std::tuple<NodeState, Restart>> {};

TEST_P(HapticNodeRestart, StartsOverFromConnectingWithARampFromTheRobotAndATare) {
  const auto [where, kind] = GetParam();
  OperatorParameters hand;
  hand.release_time_s = 0.8;  // lets go before the restart, so the re-tare sees a free handle
  Rig rig(HapticRobotParameters{}, hand);
  switch (where) {
    case NodeState::kRamping:
      rig.run(200);
      break;
    case NodeState::kTaring:
      rig.runUntil([&] { return rig.node.getState() == NodeState::kTaring; }, 10000);
      rig.run(100);
      break;
    default:
      rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
      rig.run(1000);  // pulled for 0.8 s, then released: the twin still moves
      ASSERT_GT(rig.twin.getQd().norm(), 1e-6);
      if (where == NodeState::kFrozen) {
        rig.device.setOutage(rig.device.getStation().getNumSteps(), 60);
        rig.runUntil([&] { return rig.node.getState() == NodeState::kFrozen; }, 100);
      }
  }
  ASSERT_EQ(rig.node.getState(), where);
  const NodeParameters& params = rig.node.getParameters();
  // The restart: a new session, or the reported pose moved 1.5 times the jump bound.
  const Eigen::Isometry3d X_HF = rig.node.getLastReading().X_HF;
  Eigen::Isometry3d X_shift = Eigen::Isometry3d::Identity();
  if (kind == Restart::kTranslationJump) {
    X_shift.translation() << 1.5 * params.max_pose_jump_m, 0, 0;
  } else if (kind == Restart::kRotationJump) {  // about the flange's own origin
    X_shift = Eigen::Translation3d(X_HF.translation()) *
              Eigen::AngleAxisd(1.5 * params.max_pose_jump_rad, Eigen::Vector3d::UnitZ()) *
              Eigen::Translation3d(-X_HF.translation());
  }
  rig.link.restart(kind == Restart::kNewSession ? 2 : SimulatedHapticDevice::kSessionId, X_shift);
  const double twin_time = rig.twin.getTime();
  const NodeCounters before = rig.node.getCounters();
  const std::uint64_t allocations_before = getAllocationCount();
  rig.runUntil([&] { return rig.node.getState() == NodeState::kConnecting; }, 200);
  ASSERT_EQ(rig.node.getState(), NodeState::kConnecting);
  EXPECT_EQ(rig.node.getLastCommand().state, NodeState::kConnecting) << "the device holds still";
  EXPECT_EQ(rig.twin.getQd().norm(), 0.0) << "the twin stops where it is";
  const NodeCounters& c = rig.node.getCounters();
  EXPECT_EQ(c.device_restarts, kind == Restart::kNewSession ? 1u : 0u);
  EXPECT_EQ(c.pose_jumps, kind == Restart::kNewSession ? 0u : 1u);
  EXPECT_EQ(c.startup_restarts, 0u);

  // The first setpoint after the restart is the robot's actual pose, exactly: never a jump.
  rig.run(1);
  ASSERT_EQ(rig.node.getState(), NodeState::kRamping);
  EXPECT_TRUE(rig.node.getLastCommand().X_HF_setpoint.isApprox(rig.node.getLastReading().X_HF, 0))
      << "sent\n"
      << rig.node.getLastCommand().X_HF_setpoint.matrix() << "\nrobot\n"
      << rig.node.getLastReading().X_HF.matrix();
  // Then the ramp at its speed bound, the tare, and rendering; the twin waits meanwhile.
  Eigen::Vector3d last = rig.node.getLastCommand().X_HF_setpoint.translation();
  bool bounded = true, twin_waited = true;
  rig.runUntil(
      [&] {
        const Eigen::Vector3d p = rig.node.getLastCommand().X_HF_setpoint.translation();
        bounded = bounded && (p - last).norm() <= params.ramp.speed_mps * kDt * (1 + 1e-9);
        last = p;
        if (rig.node.getState() == NodeState::kRendering) return true;
        twin_waited = twin_waited && rig.twin.getTime() == twin_time;
        return false;
      },
      20000);
  ASSERT_EQ(rig.node.getState(), NodeState::kRendering);
  EXPECT_EQ(getAllocationCount() - allocations_before, 0u) << "the restart allocated";
  EXPECT_TRUE(bounded) << "the new ramp moved faster than --ramp-speed";
  EXPECT_TRUE(twin_waited);
  EXPECT_EQ(rig.twin.getTime(), twin_time);
  rig.run(1);
  // One step of dt (to rounding: the engine keeps its own clock).
  EXPECT_DOUBLE_EQ(rig.twin.getTime(), twin_time + kDt)
      << "rendering resumes where the twin stopped";
  EXPECT_GT(c.ramp_cycles, before.ramp_cycles);
  EXPECT_GE(static_cast<double>(c.tare_cycles - before.tare_cycles),
            params.sensor.tare_duration_s / kDt - 1);
  EXPECT_EQ(rig.node.getConditioner().getBias().norm(), 0.0) << "tared on the free handle";
  // At the robot, which then keeps following: no second restart.
  EXPECT_LE((rig.node.getLastReading().X_HF.translation() -
             rig.node.getLastCommand().X_HF_setpoint.translation())
                .norm(),
            params.ramp.tolerance_m + params.ramp.speed_mps * kDt);
  rig.run(1000);
  EXPECT_EQ(c.device_restarts + c.pose_jumps, 1u);
  EXPECT_EQ(c.startup_restarts, 0u);
  EXPECT_EQ(c.freezes, where == NodeState::kFrozen ? 1u : 0u);
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
}

INSTANTIATE_TEST_SUITE_P(
    EveryState, HapticNodeRestart,
    ::testing::Combine(::testing::Values(NodeState::kRamping, NodeState::kTaring,
                                         NodeState::kRendering, NodeState::kFrozen),
                       ::testing::Values(Restart::kNewSession, Restart::kTranslationJump,
                                         Restart::kRotationJump)),
    restartCaseName);

// Renders, then restarts the device (a new session) and silences it for silent_cycles: the
// node is connecting when this returns.
void restartRenderingThenSilence(Rig& rig, int silent_cycles) {
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  rig.link.restart(2, Eigen::Isometry3d::Identity());
  rig.run(1);
  ASSERT_EQ(rig.node.getState(), NodeState::kConnecting);
  rig.device.setOutage(rig.device.getStation().getNumSteps(), silent_cycles);
}

TEST(HapticNode, ARestartAfterRenderingWhoseDeviceComesBackInTimeResumesRendering) {
  // A restart, then silence shorter than the connect timeout: the node waits, ramps and tares.
  Rig rig;
  const int silent_cycles =
      static_cast<int>(0.5 * rig.node.getParameters().connect_timeout_s / kDt);
  ASSERT_NO_FATAL_FAILURE(restartRenderingThenSilence(rig, silent_cycles));
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 4 * silent_cycles);
  EXPECT_FALSE(rig.node.hasConnectTimedOut());
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
}

TEST(HapticNode, ADeviceLostAfterRenderingEndsTheRunWithinTheConnectTimeout) {
  // A restart followed by silence for good: the node must not wait without end. It times out
  // connect_timeout_s after entering connecting (to the cycle), marked as a lost device, so the
  // app keeps the recording and fails the run.
  Rig rig;
  ASSERT_NO_FATAL_FAILURE(restartRenderingThenSilence(rig, 1'000'000));
  const int timeout_cycles = static_cast<int>(rig.node.getParameters().connect_timeout_s / kDt);
  rig.run(timeout_cycles - 1);
  EXPECT_FALSE(rig.node.hasConnectTimedOut()) << "timed out before connect_timeout_s";
  rig.run(3);
  EXPECT_TRUE(rig.node.hasConnectTimedOut());
  EXPECT_TRUE(rig.node.hasLostDevice());
}

TEST(HapticNode, NormalTrackingIsNeverAPoseJump) {
  // The simulated robot (10 Hz, 4 ms delay) following the hand's pull for 3 s: its largest
  // distance from the setpoint, against the default bound derived in docs/node.md.
  Rig rig;
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  double worst_m = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Isometry3d sent = rig.node.getLastCommand().X_HF_setpoint;
    rig.run(1);
    worst_m = std::max(worst_m,
                       (rig.node.getLastReading().X_HF.translation() - sent.translation()).norm());
  }
  std::cout << "[ measured ] largest distance of the robot from the setpoint " << worst_m
            << " m; bound " << rig.node.getParameters().max_pose_jump_m << " m\n";
  EXPECT_EQ(rig.node.getCounters().pose_jumps, 0u);
  EXPECT_EQ(rig.node.getCounters().device_restarts, 0u);
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
}

/// A robot that trails the node's setpoint by exactly `lag_cycles` cycles (transport, control
/// and its own dynamics in one delay), reporting a fresh sample every cycle; its pose is the
/// setpoint sent lag_cycles ago, plus `offset` (m, in H) once set. The wrench is the test's.
class TrailingDevice final : public HapticDevice {
 public:
  TrailingDevice(std::size_t lag_cycles, const Eigen::Isometry3d& X_HF_start)
      : lag_(lag_cycles), sent_(lag_cycles + 1, X_HF_start) {}
  const char* getName() const override { return "trailing"; }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override {
    reading.fresh = true;
    reading.valid = true;
    reading.t_ns = now_ns;
    reading.session_id = 1;
    reading.flags = kDeviceReady;
    reading.wrench_F_H = wrench_F_H;
    reading.X_HF = sent_[(next_ + sent_.size() - lag_ - 1) % sent_.size()];  // lag cycles old
    reading.X_HF.translation() += offset;
  }
  void send(std::int64_t, const DeviceCommand& command) noexcept override {
    // Follows only what a bridge follows; holds still otherwise.
    const bool follow =
        command.state != NodeState::kConnecting && command.state != NodeState::kStopping;
    const Eigen::Isometry3d held = sent_[(next_ + sent_.size() - 1) % sent_.size()];
    sent_[next_] = follow ? command.X_HF_setpoint : held;
    next_ = (next_ + 1) % sent_.size();
  }
  DeviceLinkStats getLinkStats() const override { return {}; }

  Vector6d wrench_F_H = Vector6d::Zero();  // applied, at F in H [N; N m]
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

 private:
  std::size_t lag_;
  std::vector<Eigen::Isometry3d> sent_;  // the last lag + 1 poses the robot was told (a ring)
  std::size_t next_ = 0;
};

struct TrailingRig {
  explicit TrailingRig(const NodeParameters& params = {})
      : twin(panda(), TwinParameters{}, TwinPlacement{},
             getHomeConfiguration(getBuiltinModel("panda"), *panda())),
        device(kLagCycles, twin.getX_HF_setpoint()),
        node(twin, device, params, nullptr) {}
  void run(int cycles) {
    for (int k = 0; k < cycles; ++k) {
      node.cycle(now);
      now += kPeriodNs;
    }
  }
  /// Renders, then pushes the handle along +y (N) until the setpoint moves at the limiter's
  /// speed bound for longer than the lag; returns false if it never got there.
  bool pushToFullSpeed(double force_N) {
    for (int k = 0; k < 20000 && node.getState() != NodeState::kRendering; ++k) run(1);
    if (node.getState() != NodeState::kRendering) return false;
    device.wrench_F_H[1] = force_N;
    const double v_max = node.getParameters().limits.max_speed_mps;
    int at_full_speed = 0;
    for (int k = 0; k < 5000 && at_full_speed <= static_cast<int>(kLagCycles); ++k) {
      const Eigen::Vector3d before = node.getLastCommand().X_HF_setpoint.translation();
      run(1);
      const double v = (node.getLastCommand().X_HF_setpoint.translation() - before).norm() / kDt;
      at_full_speed = v >= v_max * (1.0 - 1e-9) ? at_full_speed + 1 : 0;
    }
    return at_full_speed > static_cast<int>(kLagCycles);
  }
  static constexpr std::size_t kLagCycles = 40;  // 40 ms at 1 kHz

  Twin twin;
  TrailingDevice device;
  HapticNode node;
  std::int64_t now = 5'000'000'000;
};

// Issue 14 follow-up: the pose-jump check compared the robot with the LAST setpoint, so a robot
// 40 ms behind its setpoint at the limiter's 1 m/s (4 cm) was taken for a jump (the bound is
// 2 cm) and restarted mid-session. The robot is on its path when it is near any setpoint sent
// during the last max_tracking_lag_s.
TEST(HapticNode, ARobotTrailingItsSetpointBy40msAt1mpsIsNeverAPoseJump) {
  TrailingRig rig;
  const NodeParameters& params = rig.node.getParameters();
  ASSERT_GE(params.max_tracking_lag_s, TrailingRig::kLagCycles * kDt) << "the default covers it";
  ASSERT_TRUE(rig.pushToFullSpeed(100.0))
      << "the setpoint never reached the speed bound for the lag: " << rig.node.getState()
      << " after " << rig.node.getCounters().pose_jumps << " pose jumps";
  double worst_m = 0.0;
  for (int k = 0; k < 100 && rig.node.getState() == NodeState::kRendering; ++k) {
    rig.run(1);
    worst_m = std::max(worst_m, (rig.node.getLastReading().X_HF.translation() -
                                 rig.node.getLastCommand().X_HF_setpoint.translation())
                                    .norm());
  }
  std::cout << "[ measured ] the robot trailed the last setpoint by up to " << worst_m
            << " m; bound " << params.max_pose_jump_m << " m\n";
  EXPECT_GT(worst_m, params.max_pose_jump_m) << "the last setpoint alone would call it a jump";
  EXPECT_EQ(rig.node.getCounters().pose_jumps, 0u);
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
}

TEST(HapticNode, AFourCentimetreJumpOffTheRecentPathStillTrips) {
  TrailingRig rig;
  ASSERT_TRUE(rig.pushToFullSpeed(100.0));
  ASSERT_EQ(rig.node.getCounters().pose_jumps, 0u);
  // Across the motion (along +y): 4 cm off every pose of the path.
  rig.device.offset << 0.04, 0, 0;
  ASSERT_GT(0.04, rig.node.getParameters().max_pose_jump_m);
  rig.run(1);
  EXPECT_EQ(rig.node.getCounters().pose_jumps, 1u);
  EXPECT_EQ(rig.node.getState(), NodeState::kConnecting);
}

TEST(HapticNode, TheDerivedPoseJumpBoundsFollowTheActualParameters) {
  // 0 (the default) is derived from the parameters given, not from the struct's defaults.
  NodeParameters p;
  p.limits.max_speed_mps = 0.5;
  p.watchdog_timeout_s = 0.04;
  const NodeParameters r = p.resolved();
  EXPECT_EQ(r.max_pose_jump_m,
            std::min(p.limits.max_step_m * p.rate_hz, p.limits.max_speed_mps) * 0.04);
  EXPECT_EQ(r.max_pose_jump_rad,
            std::min(p.limits.max_step_rad * p.rate_hz, p.limits.max_speed_radps) * 0.04);
  EXPECT_EQ(r.reconnect_timeout_s, kReconnectWatchdogs * 0.04);
  // The link's default is the node's derived one for the default watchdog.
  EXPECT_EQ(NodeParameters{}.resolved().reconnect_timeout_s, NodeLinkConfig{}.reconnect_timeout_s);
  // A bound given is kept; the path holds rate * lag + 1 setpoints.
  p.max_pose_jump_m = 0.05;
  EXPECT_EQ(p.resolved().max_pose_jump_m, 0.05);
  EXPECT_EQ(
      NodeParameters{}.getTrackingPathPoses(),
      static_cast<std::size_t>(std::lround(NodeParameters{}.max_tracking_lag_s * 1000.0)) + 1);
}

TEST(HapticNodeTrackingPath, KeepsTheNewestPosesAndFindsAPoseNearAnyOfThem) {
  TrackingPath path(3);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  path.reset(X);
  for (int k = 1; k <= 4; ++k) {  // x = 0.1 ... 0.4: the first two fall out
    X.translation().x() = 0.1 * k;
    path.push(X);
  }
  EXPECT_EQ(path.getSize(), 3u);
  Eigen::Isometry3d probe = Eigen::Isometry3d::Identity();
  probe.translation() << 0.2 + 0.009, 0.0, 0.0;
  EXPECT_TRUE(path.isNear(probe, 0.01, 0.01)) << "the oldest kept pose";
  probe.translation().x() = 0.1;
  EXPECT_FALSE(path.isNear(probe, 0.01, 0.01)) << "dropped";
  probe.translation().x() = 0.4;
  probe.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(path.isNear(probe, 0.01, 0.01)) << "near in translation, turned too far";
  EXPECT_TRUE(path.isNear(probe, 0.01, 0.03));
  probe.translation().x() = std::nan("");
  EXPECT_FALSE(path.isNear(probe, 1.0, 1.0));
  path.reset(Eigen::Isometry3d::Identity());
  EXPECT_EQ(path.getSize(), 1u);
  EXPECT_THROW(TrackingPath(0), ParameterError);
  EXPECT_THROW(TrackingPath(kMaxTrackingPathPoses + 1), ParameterError);
}

TEST(HapticNodeTrackingPath, MeasuresTheCheckOfAPoseOffThePath) {
  // Not asserted (wall clock): the cost per fresh sample when the pose is near no pose of the
  // path (the worst case: every pose is checked), for the default path and for the largest.
  for (const std::size_t n : {NodeParameters{}.getTrackingPathPoses(), kMaxTrackingPathPoses}) {
    TrackingPath path(n);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    path.reset(X);
    for (std::size_t k = 1; k < n; ++k) {
      X.translation().x() = 1e-6 * static_cast<double>(k);  // within 0.02 m of the origin
      path.push(X);
    }
    // Near every pose in translation but turned 0.1 rad: both tests run for each pose.
    Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
    off.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const int repeats = 200;
    bool any = false;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r) any = any || path.isNear(off, 0.02, 0.06);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
        repeats;
    EXPECT_FALSE(any);
    std::cout << "[ measured ] a pose off a path of " << n << " setpoints: " << us
              << " us per check\n";
  }
}

/// The UDP link without sockets: the node's NodeLinkSession and a bridge's DeviceLinkSession
/// hand their datagrams to each other directly, in front of the simulated robot, as
/// UdpHapticDevice and haptictwin-device-sim do over UDP. resetSequence() makes the bridge
/// number its samples from 1 again within its session (a bridge that lost its counter).
class LinkedDevice final : public HapticDevice {
 public:
  explicit LinkedDevice(SimulatedHapticDevice& robot, const NodeLinkConfig& config)
      : robot_(robot), node_(kBridgeAt, nullptr, config), bridge_(nullptr) {}
  void resetSequence() {
    reset_session_ = bridge_.getSessionId();
    reset_sequence_ = 0;
  }
  const char* getName() const override { return "linked"; }
  void poll(std::int64_t now_ns, DeviceReading& reading) noexcept override {
    reading.fresh = false;
    robot_.poll(now_ns, robot_reading_);
    if (robot_reading_.fresh && bridge_.isBound()) {
      SensorPacket p;
      p.wrench_F_H = robot_reading_.wrench_F_H;
      p.X_HF = robot_reading_.X_HF;
      p.status = robot_reading_.flags;
      std::size_t n = bridge_.encodeSensor(p, buf_.data(), buf_.size());
      if (reset_session_ != 0 && bridge_.getSessionId() == reset_session_) {
        p.sequence = ++reset_sequence_;  // the same session, its sequence from 1 again
        n = encode(p, buf_.data(), buf_.size());
      }
      if (node_.receive(buf_.data(), n, kBridgeAt, now_ns, sensor_).event == LinkEvent::kAccepted) {
        reading.fresh = reading.valid = true;
        reading.t_ns = now_ns;
        reading.session_id = sensor_.session;
        reading.wrench_F_H = sensor_.wrench_F_H;
        reading.X_HF = sensor_.X_HF;
        reading.flags = sensor_.status;
      }
    }
    if (node_.update(now_ns)) reading.session_id = 0;  // as UdpHapticDevice::poll
  }
  void send(std::int64_t now_ns, const DeviceCommand& command) noexcept override {
    std::size_t n = node_.makeHello(now_ns, buf_.data(), buf_.size());
    SetpointPacket p;
    if (node_.isBound()) {
      p.X_HF_setpoint = command.X_HF_setpoint;
      p.node_state = static_cast<std::uint32_t>(command.state);
      n = node_.encodeSetpoint(p, buf_.data(), buf_.size());
    }
    DeviceCommand followed = command;
    followed.state = NodeState::kConnecting;  // the robot holds unless the bridge took it
    if (n > 0) {
      const LinkResult r =
          bridge_.receive(buf_.data(), n, kNodeAt, now_ns, setpoint_, reply_.data(), reply_.size());
      if (r.event == LinkEvent::kAccepted) followed = command;
      if (r.reply_size > 0) node_.receive(reply_.data(), r.reply_size, kBridgeAt, now_ns, sensor_);
    }
    robot_.send(now_ns, followed);
  }
  DeviceLinkStats getLinkStats() const override { return {}; }
  const NodeLinkSession& getNodeSession() const { return node_; }
  const DeviceLinkSession& getBridgeSession() const { return bridge_; }

 private:
  static constexpr UdpEndpoint kBridgeAt{0x7F000001u, 47000}, kNodeAt{0x7F000001u, 40001};
  SimulatedHapticDevice& robot_;
  NodeLinkSession node_;
  DeviceLinkSession bridge_;
  DeviceReading robot_reading_;
  SensorPacket sensor_;
  SetpointPacket setpoint_;
  std::uint64_t reset_session_ = 0, reset_sequence_ = 0;
  std::array<std::uint8_t, kMaxPacketSize> buf_{}, reply_{};
};

// Issue 14 follow-up: a bridge that reset its sequence but kept its session was never
// recovered: its samples were stale forever and the twin stayed frozen. With no sample taken
// for the reconnect timeout, the node starts a new handshake; the bridge welcomes its own bound
// node again, and the node ramps and tares in the new session.
TEST(HapticNode, ABridgeThatResetsItsSequenceIsReconnectedThenRampedAndTared) {
  OperatorParameters hand;
  hand.release_time_s = 0.8;  // lets go before the reset, so the re-tare sees a free handle
  Twin twin(panda(), TwinParameters{}, TwinPlacement{},
            getHomeConfiguration(getBuiltinModel("panda"), *panda()));
  SimulatedHapticDevice robot(
      SimulatedStation({}, hand, Rig::defaultHand(), kDt,
                       Rig::offset(twin.getX_HF_setpoint(), Eigen::Vector3d(0.03, -0.02, 0.02))));
  const NodeParameters params = NodeParameters{}.resolved();
  NodeLinkConfig config;
  config.reconnect_timeout_s = params.reconnect_timeout_s;
  LinkedDevice link(robot, config);
  HapticNode node(twin, link, params, nullptr);
  std::int64_t now = 5'000'000'000;
  auto runUntil = [&](NodeState s, int max) {
    int k = 0;
    for (; k < max && node.getState() != s; ++k, now += kPeriodNs) node.cycle(now);
    return k;
  };
  runUntil(NodeState::kRendering, 20000);
  ASSERT_EQ(node.getState(), NodeState::kRendering);
  for (int k = 0; k < 1000; ++k, now += kPeriodNs) node.cycle(now);
  ASSERT_EQ(node.getState(), NodeState::kRendering);
  const std::uint64_t first_session = link.getNodeSession().getSessionId();
  const NodeCounters before = node.getCounters();

  link.resetSequence();
  const std::uint64_t allocations_before = getAllocationCount();
  // Frozen at the watchdog, then connecting at the reconnect timeout (+ the cycle that sees it).
  const int max_cycles = static_cast<int>(std::lround(params.reconnect_timeout_s / kDt)) + 2;
  const int cycles = runUntil(NodeState::kConnecting, max_cycles + 1);
  ASSERT_EQ(node.getState(), NodeState::kConnecting) << "the stale session is never left";
  EXPECT_LE(cycles, max_cycles);
  const NodeCounters& c = node.getCounters();
  EXPECT_EQ(c.watchdog_trips, before.watchdog_trips + 1);
  EXPECT_EQ(c.device_restarts, before.device_restarts + 1);
  EXPECT_EQ(link.getNodeSession().getStats().reconnects, 1u);
  EXPECT_GT(link.getNodeSession().getStats().rejects.get(LinkReject::kStale) +
                link.getNodeSession().getStats().rejects.get(LinkReject::kDuplicate),
            0u);

  // A new session with the same bridge (its own node's Hello is welcomed, not refused busy),
  // then a ramp, a tare, and rendering again.
  runUntil(NodeState::kRendering, 20000);
  ASSERT_EQ(node.getState(), NodeState::kRendering);
  EXPECT_EQ(getAllocationCount() - allocations_before, 0u) << "the reconnection allocated";
  EXPECT_NE(link.getNodeSession().getSessionId(), first_session);
  EXPECT_EQ(link.getBridgeSession().getSessionId(), link.getNodeSession().getSessionId());
  EXPECT_EQ(
      link.getBridgeSession().getStats().refusals[static_cast<std::size_t>(RefuseReason::kBusy)],
      0u);
  EXPECT_GT(c.ramp_cycles, before.ramp_cycles);
  EXPECT_GE(static_cast<double>(c.tare_cycles - before.tare_cycles),
            params.sensor.tare_duration_s / kDt - 1);
  for (int k = 0; k < 500; ++k, now += kPeriodNs) node.cycle(now);
  EXPECT_EQ(node.getState(), NodeState::kRendering);
  EXPECT_EQ(c.device_restarts, before.device_restarts + 1);
  EXPECT_EQ(c.pose_jumps, 0u);
}

TEST(HapticNode, RecordsEveryTwinStepInOrder) {
  Rig rig;
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  rig.run(1500);
  NodeRecord r;
  std::uint64_t expected = 1;
  double last_t = 0.0;
  while (rig.ring.pop(r)) {
    EXPECT_EQ(r.twin_step, expected++);
    EXPECT_GT(r.twin_time_s, last_t);
    last_t = r.twin_time_s;
  }
  EXPECT_EQ(expected - 1, rig.node.getCounters().rendering_cycles);
  EXPECT_EQ(rig.node.getCounters().records_dropped, 0u);
}

TEST(HapticNode, StopHoldsTheSetpointAndStepsNoMore) {
  Rig rig;
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  rig.run(500);
  rig.node.requestStop();
  rig.run(1);
  const Eigen::Isometry3d held = rig.node.getLastCommand().X_HF_setpoint;
  const double t = rig.twin.getTime();
  rig.run(50);
  EXPECT_EQ(rig.node.getState(), NodeState::kStopping);
  EXPECT_EQ(rig.device.getStation().getNodeState(), NodeState::kStopping);
  EXPECT_EQ(rig.twin.getTime(), t);
  EXPECT_TRUE(rig.node.getLastCommand().X_HF_setpoint.isApprox(held, 0.0));
}

// runRealtime's step count went through llround(max(duration, 0) * rate): NaN passed max() and
// llround of NaN or of a huge product is unspecified. It goes through countSteps now, bounded by
// a week at 10 kHz, and a refusal comes before the first cycle.
TEST(HapticNode, RealtimeStepCountsRefuseNonFiniteAndHugeDurationsAndRates) {
  const double nan = std::nan(""), inf = INFINITY;
  EXPECT_EQ(countRealtimeSteps(0.0, 1000.0), 0u);  // until stopped
  EXPECT_EQ(countRealtimeSteps(-1.0, 1000.0), 0u);
  EXPECT_EQ(countRealtimeSteps(2.5, 1000.0), 2500u);
  EXPECT_EQ(countRealtimeSteps(kMaxRunTime_s, kMaxRealtimeRate_hz), kMaxRealtimeSteps);
  for (const double duration : {nan, inf, -inf, 1e300, kMaxRunTime_s * 1.001}) {
    EXPECT_THROW(countRealtimeSteps(duration, kMaxRealtimeRate_hz), std::invalid_argument)
        << duration;
  }
  for (const double rate : {nan, inf, 0.0, -1000.0, 1e300}) {
    EXPECT_THROW(countRealtimeSteps(1.0, rate), std::invalid_argument) << rate;
  }
  try {
    countRealtimeSteps(1e300, 1000.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit of " +
                                         std::to_string(kMaxRealtimeSteps) + " steps"),
              std::string::npos)
        << e.what();
  }
  Rig rig;
  const std::atomic<bool> stop{false};
  CycleStats stats(1'000'000);
  EXPECT_THROW(runRealtime(rig.node, stop, nan, stats), std::invalid_argument);
  EXPECT_EQ(rig.node.getCounters().cycles, 0u);  // refused without running
  EXPECT_EQ(stats.getNumCycles(), 0u);
}

TEST(HapticNode, ConnectTimeoutWithoutSamples) {
  Rig rig;
  rig.device.setOutage(0, 1'000'000);
  rig.run(static_cast<int>(rig.node.getParameters().connect_timeout_s / kDt) + 5);
  EXPECT_TRUE(rig.node.hasConnectTimedOut());
  EXPECT_EQ(rig.node.getState(), NodeState::kConnecting);
}

class HapticNodeAllocations : public ::testing::TestWithParam<EngineKind> {};

TEST_P(HapticNodeAllocations, TheWholeCycleAllocatesNothing) {
  // Neither engine allocates per step, so the node's whole cycle must not either.
  Rig rig(HapticRobotParameters{}, OperatorParameters{}, Rig::defaultHand(),
          Eigen::Vector3d(0.01, 0, 0), NodeParameters{}, GetParam());
  // Every state of a session: connecting, ramping, taring and then rendering.
  const std::uint64_t before = getAllocationCount();
  rig.runUntil([&] { return rig.node.getState() == NodeState::kRendering; }, 10000);
  rig.run(2000);
  EXPECT_EQ(getAllocationCount() - before, 0u);
  EXPECT_GT(rig.node.getCounters().ramp_cycles, 100u);
  EXPECT_EQ(rig.node.getState(), NodeState::kRendering);
}

INSTANTIATE_TEST_SUITE_P(BothEngines, HapticNodeAllocations,
                         ::testing::Values(EngineKind::kSimbody, EngineKind::kReference),
                         [](const ::testing::TestParamInfo<EngineKind>& p) {
                           return std::string(toString(p.param));
                         });

TEST(HapticNode, RejectsBadParameters) {
  // Refused, naming the field at fault.
  auto refusedNaming = [](const NodeParameters& bad, const char* field) {
    try {
      bad.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  NodeParameters p;
  // A jump bound below one cycle's setpoint step would take normal tracking for a restart.
  p.max_pose_jump_m = 0.5 * std::min(p.limits.max_step_m, p.limits.max_speed_mps / p.rate_hz);
  refusedNaming(p, "max_pose_jump_m");
  p = NodeParameters{};
  p.max_pose_jump_rad = std::nan("");
  EXPECT_THROW(p.validate(), ParameterError);
  p = NodeParameters{};
  p.max_tracking_lag_s = 5.0;  // more setpoints than kMaxTrackingPathPoses at 1 kHz
  refusedNaming(p, "max_tracking_lag_s");
  p = NodeParameters{};
  p.reconnect_timeout_s = 0.5 * p.watchdog_timeout_s;  // before the freeze
  refusedNaming(p, "reconnect_timeout_s");
  p = NodeParameters{};
  p.watchdog_timeout_s = 0.0005;  // shorter than a cycle at 1 kHz
  EXPECT_THROW(p.validate(), ParameterError);
  p = NodeParameters{};
  p.rate_hz = std::nan("");
  EXPECT_THROW(p.validate(), ParameterError);
}

}  // namespace
}  // namespace haptictwin
