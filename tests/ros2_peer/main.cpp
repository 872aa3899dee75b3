// haptictwin-ros2-peer: the ROS 2 side of a UR16e set-up, for the tests of haptictwin-node
// --device ros2 (docs/ros2.md). With plain Cyclone DDS and ROS 2's wire conventions it plays
// ur_robot_driver (JointState on /joint_states, or the flange's PoseStamped), the
// force_torque_sensor_broadcaster (WrenchStamped at the flange, in tool0's axes, at 500 Hz) and
// cartesian_motion_controller (takes the target PoseStamped). The robot and the hand are the
// simulated station of haptictwin-device-sim, stepped at 1 kHz on an absolute-deadline clock. A
// receiver thread takes the targets (the latency: now - their stamp) and checks the twin's
// JointState, /tf and robot description. At exit: a JSON report; exit code 1 when a check failed.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "app_options.hpp"
#include "command_line.hpp"
#include "damped_ik.hpp"
#include "geometry_msgs/msg/dds_/PoseStamped_.h"
#include "geometry_msgs/msg/dds_/WrenchStamped_.h"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/simulated_station.hpp"
#include "latency_stats.hpp"
#include "peer_dds.hpp"
#include "peer_options.hpp"
#include "sensor_msgs/msg/dds_/JointState_.h"
#include "stop_signals.hpp"
#include "twin_checks.hpp"

using namespace haptictwin;
using namespace haptictwin::peer;

namespace {

constexpr double kStill_m = 1e-6, kStill_rad = 1e-6;  // a target within these has not moved
constexpr double kIkTolerance = 1e-6;                 // m and rad: the IK check's bound
constexpr double kUnitQuaternionTolerance = 1e-6;

void setStamp(builtin_interfaces_msg_dds__Time_& stamp, std::int64_t t_ns) {
  stamp.sec_ = static_cast<std::int32_t>(t_ns / 1'000'000'000);
  stamp.nanosec_ = static_cast<std::uint32_t>(t_ns % 1'000'000'000);
}
std::int64_t stampNs(const builtin_interfaces_msg_dds__Time_& stamp) {
  return static_cast<std::int64_t>(stamp.sec_) * 1'000'000'000 + stamp.nanosec_;
}
char* text(const std::string& s) {
  return const_cast<char*>(s.c_str());
}  // written, not kept

// The newest target, from the receiver thread to the station's loop.
struct TargetBox {
  std::mutex mutex;
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  std::uint64_t count = 0;
};

// The receiver thread's state: what it took and what it checked.
struct Received {
  explicit Received(std::size_t expected_targets, TwinChecks checks)
      : latency(expected_targets), twin(std::move(checks)) {}
  LatencyStats latency;
  TwinChecks twin;
  CheckCount targets;  // frame_id = the base frame, a finite pose with a unit quaternion
  std::uint64_t unstamped = 0, joint_states = 0, tf = 0, descriptions = 0;
};

template <class T, class F>
void takeAll(dds_entity_t reader, F&& on_sample) {
  constexpr int kBatch = 16;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) on_sample(*static_cast<const T*>(samples[i]));
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

void checkTarget(const geometry_msgs_msg_dds__PoseStamped_& m, const std::string& base_frame,
                 Received& r, TargetBox& box) {
  const std::string frame = m.header_.frame_id_ ? m.header_.frame_id_ : "";
  const auto& p = m.pose_.position_;
  const auto& q = m.pose_.orientation_;
  const Eigen::Quaterniond quat(q.w_, q.x_, q.y_, q.z_);
  if (frame != base_frame) {
    r.targets.fail("a target's frame_id is '" + frame + "', not the base frame '" + base_frame +
                   "'");
    return;
  }
  if (!std::isfinite(p.x_ + p.y_ + p.z_) || !std::isfinite(quat.coeffs().sum()) ||
      std::fabs(quat.norm() - 1.0) > kUnitQuaternionTolerance) {
    r.targets.fail("a target's pose is not finite or its quaternion is not of unit length");
    return;
  }
  r.targets.pass();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.x_, p.y_, p.z_);
  X.linear() = quat.normalized().toRotationMatrix();
  std::lock_guard<std::mutex> lock(box.mutex);
  box.X_HF = X;
  ++box.count;
}

void receive(PeerDds& dds, const PeerOptions& o, Received& r, TargetBox& box,
             const std::atomic<bool>& done) {
  while (!done.load()) {
    dds_attach_t triggered[4];
    dds_waitset_wait(dds.waitset, triggered, 4, DDS_MSECS(50));
    takeAll<geometry_msgs_msg_dds__PoseStamped_>(dds.target_reader, [&](const auto& m) {
      const std::int64_t now = realtimeNow_ns();
      const std::int64_t stamp = stampNs(m.header_.stamp_);
      if (stamp == 0) {
        ++r.unstamped;
      } else {
        r.latency.add(now - stamp);
      }
      checkTarget(m, o.base_frame, r, box);
    });
    takeAll<sensor_msgs_msg_dds__JointState_>(dds.twin_joint_state_reader, [&](const auto& m) {
      ++r.joint_states;
      r.twin.onJointState(m);
    });
    takeAll<tf2_msgs_msg_dds__TFMessage_>(dds.tf_reader, [&](const auto& m) {
      ++r.tf;
      r.twin.onTf(m);
    });
    takeAll<std_msgs_msg_dds__String_>(dds.description_reader, [&](const auto& m) {
      ++r.descriptions;
      r.twin.onDescription(m);
    });
  }
}

// What the station's loop publishes, and counts.
struct Sent {
  std::uint64_t wrenches = 0, wrong_frame = 0, silent_skipped = 0, poses = 0;
  std::int64_t last_wrench_ns = -1;   ///< CLOCK_MONOTONIC
  double longest_wrench_gap_s = 0.0;  ///< between two published wrenches, by the wall clock
};

class Publisher {
 public:
  Publisher(const PeerOptions& o, PeerDds& dds, const RobotModel& ur16e, Eigen::VectorXd q_home)
      : o_(o), dds_(dds), ik_(ur16e, std::move(q_home)) {
    for (const Joint& j : ur16e.getJoints()) names_.push_back(text(j.name));
    q_.resize(names_.size());
  }

  // One sample of each stream, stamped now (CLOCK_REALTIME). since_grip_s (s, the peer's
  // monotonic clock; < 0 before the grip) times the injected faults.
  void publish(const SimulatedStation& station, double since_grip_s, Sent& sent) {
    const std::int64_t stamp = realtimeNow_ns();
    publishWrench(station, since_grip_s, stamp, sent);
    publishPose(station.getX_HF(), stamp);
    ++sent.poses;
  }
  // The IK's first solve from the home configuration may take many iterations.
  void solveStart(const Eigen::Isometry3d& X_HF) { checkIk(ik_.solve(X_HF, 500)); }

  CheckCount ik;
  double max_residual_m = 0.0, max_residual_rad = 0.0;

 private:
  // The faults are timed by the wall clock, not by the hand's steps: a peer that falls behind on
  // a loaded machine steps slower than the node renders, and a fault timed in its steps could
  // come after the node's session has ended.
  void publishWrench(const SimulatedStation& station, double since_grip_s, std::int64_t stamp,
                     Sent& sent) {
    const double t = since_grip_s;
    const bool gripped = since_grip_s >= 0.0;
    if (gripped && o_.silent_at_s >= 0.0 && t >= o_.silent_at_s &&
        t < o_.silent_at_s + o_.silent_for_s) {
      ++sent.silent_skipped;
      return;
    }
    // The sensor's reading at F, in its own convention, in F's axes (a wrist sensor).
    const Vector6d w_F_H = asReported(o_.sensor_reports, station.getMeasuredWrench_F_H());
    const Eigen::Matrix3d R_FH = station.getX_HF().linear().transpose();
    Eigen::Vector3d f_F = R_FH * w_F_H.head<3>();
    const Eigen::Vector3d m_F = R_FH * w_F_H.tail<3>();
    geometry_msgs_msg_dds__WrenchStamped_ msg{};
    setStamp(msg.header_.stamp_, stamp);
    msg.header_.frame_id_ = text(o_.sensor_frame);
    if (gripped && o_.wrong_frame_at_s >= 0.0 && t >= o_.wrong_frame_at_s &&
        sent.wrong_frame < o_.wrong_frame_count) {
      msg.header_.frame_id_ = text(o_.wrong_frame_id);
      f_F.z() += o_.wrong_frame_force_N;
      ++sent.wrong_frame;
    }
    msg.wrench_.force_ = {f_F.x(), f_F.y(), f_F.z()};
    msg.wrench_.torque_ = {m_F.x(), m_F.y(), m_F.z()};
    checkDds(dds_write(dds_.wrench_writer, &msg), "dds_write (wrench)");
    ++sent.wrenches;
    const std::int64_t now = monotonicNow_ns();
    if (sent.last_wrench_ns >= 0) {
      sent.longest_wrench_gap_s = std::max(sent.longest_wrench_gap_s,
                                           static_cast<double>(now - sent.last_wrench_ns) * 1e-9);
    }
    sent.last_wrench_ns = now;
  }

  void publishPose(const Eigen::Isometry3d& X_HF, std::int64_t stamp) {
    if (o_.pose_source == "pose") {
      geometry_msgs_msg_dds__PoseStamped_ msg{};
      setStamp(msg.header_.stamp_, stamp);
      msg.header_.frame_id_ = text(o_.base_frame);
      const Eigen::Quaterniond q(X_HF.linear());
      msg.pose_.position_ = {X_HF.translation().x(), X_HF.translation().y(),
                             X_HF.translation().z()};
      msg.pose_.orientation_ = {q.x(), q.y(), q.z(), q.w()};
      checkDds(dds_write(dds_.pose_writer, &msg), "dds_write (pose)");
      return;
    }
    checkIk(ik_.solve(X_HF));  // the UR16e's base_link is H, its tool0 F
    for (std::size_t i = 0; i < q_.size(); ++i) q_[i] = ik_.getQ()[static_cast<Eigen::Index>(i)];
    sensor_msgs_msg_dds__JointState_ msg{};
    setStamp(msg.header_.stamp_, stamp);
    msg.header_.frame_id_ = text(empty_);
    msg.name_._length = msg.name_._maximum = static_cast<std::uint32_t>(names_.size());
    msg.name_._buffer = names_.data();
    msg.position_._length = msg.position_._maximum = static_cast<std::uint32_t>(q_.size());
    msg.position_._buffer = q_.data();
    checkDds(dds_write(dds_.pose_writer, &msg), "dds_write (joint states)");
  }

  void checkIk(const IkResult& r) {
    max_residual_m = std::max(max_residual_m, r.residual_m);
    max_residual_rad = std::max(max_residual_rad, r.residual_rad);
    if (r.residual_m > kIkTolerance || r.residual_rad > kIkTolerance) {
      ik.fail("the UR16e's IK left " + std::to_string(r.residual_m) + " m and " +
              std::to_string(r.residual_rad) + " rad after " + std::to_string(r.iterations) +
              " iterations (the pose is out of reach: --start-pose, the twin's X_HR)");
    } else {
      ik.pass();
    }
  }

  const PeerOptions& o_;
  PeerDds& dds_;
  DampedIk ik_;
  std::vector<char*> names_;
  std::vector<double> q_;
  const std::string empty_;
};

bool isStill(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() <= kStill_m &&
         Eigen::AngleAxisd(a.linear() * b.linear().transpose()).angle() <= kStill_rad;
}

// A check that was never exercised fails when the twin is expected.
nlohmann::json checkJson(const CheckCount& c, bool required, bool& ok) {
  nlohmann::json j = c.toJson();
  const bool exercised = c.passed + c.failed > 0;
  j["ok"] = c.failed == 0 && (exercised || !required);
  if (!exercised && required) j["first_failure"] = "never exercised (nothing arrived)";
  ok = ok && j["ok"].get<bool>();
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    PeerOptions o;
    if (!parsePeerOptions(argc, argv, o, std::cout)) return 0;
    const Eigen::Isometry3d X_HF_start = app::parsePose("start-pose", o.start_pose);
    const BuiltinModel ur16e_builtin = getBuiltinModel("ur16e");
    const RobotModel ur16e = loadBuiltinModel("ur16e");
    auto twin = std::make_shared<const RobotModel>(loadBuiltinModel(o.twin_model));
    TwinChecks checks(twin, app::parsePose("X_HR", o.X_HR), o.base_frame, o.tf_prefix);

    PeerDds dds(o);
    const std::atomic<bool>& stop = app::installStopSignals();
    const double period_s = 1.0 / o.rate_hz;
    SimulatedStation station(o.robot, o.hand,
                             app::makeHandTarget(o.motion, Eigen::Isometry3d::Identity()), period_s,
                             X_HF_start);
    Publisher publisher(o, dds, ur16e, getHomeConfiguration(ur16e_builtin, ur16e));
    if (o.pose_source == "joint-states") publisher.solveStart(X_HF_start);

    Received received(static_cast<std::size_t>(o.duration_s * 1000.0 * 1.2), std::move(checks));
    TargetBox box;
    std::atomic<bool> done{false};
    std::thread receiver([&] { receive(dds, o, received, box, done); });
    std::cout << "haptictwin-ros2-peer: domain " << dds.domain << ", wrench on "
              << wireTopic(o.wrench_topic) << " (" << o.wrench_reliability << ", "
              << o.publish_rate_hz << " Hz), "
              << wireTopic(o.pose_source == "pose" ? o.pose_topic : o.joint_state_topic)
              << ", targets from " << wireTopic(o.target_topic) << std::endl;

    Sent sent;
    DeviceCommand command;
    std::uint64_t targets_used = 0, steps = 0;
    std::int64_t last_target_ns = -1, still_since_ns = -1, grip_ns = -1;
    Eigen::Isometry3d still_ref = X_HF_start;
    bool grip = false;
    const auto decimation = static_cast<std::uint64_t>(std::lround(o.rate_hz / o.publish_rate_hz));
    PeriodicClock clock(static_cast<std::int64_t>(std::llround(1e9 * period_s)));
    const std::int64_t t0 = monotonicNow_ns();
    // A failure in the loop still stops and joins the receiver and writes the report.
    std::string loop_error;
    try {
      clock.start();
      for (;;) {
        clock.waitNext();
        const std::int64_t now = monotonicNow_ns();
        if (stop.load() || (now - t0) * 1e-9 > o.duration_s) break;
        {
          std::lock_guard<std::mutex> lock(box.mutex);
          if (box.count != targets_used) {
            targets_used = box.count;
            command.X_HF_setpoint = box.X_HF;
            last_target_ns = now;
          }
        }
        if (last_target_ns >= 0) {
          const double silence_s = (now - last_target_ns) * 1e-9;
          if (o.exit_after_silence_s > 0.0 && silence_s > o.exit_after_silence_s) break;
          // A person waits for the robot to come to rest (the ramp's end and the tare) to grip.
          if (still_since_ns < 0 || !isStill(command.X_HF_setpoint, still_ref)) {
            still_ref = command.X_HF_setpoint;
            still_since_ns = now;
          }
          if (!grip && (now - still_since_ns) * 1e-9 >= o.grip_after_still_s) {
            grip = true;
            grip_ns = now;
            std::cout << "haptictwin-ros2-peer: gripped at " << (now - t0) * 1e-9 << " s after "
                      << targets_used << " targets" << std::endl;  // the SIGTERM test waits for it
          }
          // No target for the timeout: hold still (a controller's own safety), as the bridge does.
          command.state = silence_s > o.setpoint_timeout_s
                              ? NodeState::kConnecting
                              : (grip ? NodeState::kRendering : NodeState::kRamping);
          station.applyCommand(command);
        }
        station.step();
        if (steps++ % decimation == 0) {
          publisher.publish(station, grip ? static_cast<double>(now - grip_ns) * 1e-9 : -1.0, sent);
        }
      }
    } catch (const std::exception& e) {
      loop_error = app::describeFailure(e);
    }
    done = true;
    receiver.join();

    bool ok = loop_error.empty();
    nlohmann::json report;
    report["domain"] = dds.domain;
    report["sent"] = {{"wrenches", sent.wrenches},
                      {"wrong_frame", sent.wrong_frame},
                      {"silent_skipped", sent.silent_skipped},
                      {"longest_wrench_gap_s", sent.longest_wrench_gap_s},
                      {"poses", sent.poses}};
    report["received"] = {{"targets", received.targets.passed + received.targets.failed},
                          {"targets_unstamped", received.unstamped},
                          {"twin_joint_states", received.joint_states},
                          {"tf", received.tf},
                          {"descriptions", received.descriptions},
                          {"tf_pending_at_exit", received.twin.getPendingTf()}};
    report["checks"] = {
        {"targets", checkJson(received.targets, o.expect_twin, ok)},
        {"twin_joint_states", checkJson(received.twin.jointStates(), o.expect_twin, ok)},
        {"tf", checkJson(received.twin.tf(), o.expect_twin, ok)},
        {"description", checkJson(received.twin.description(), o.expect_twin, ok)},
        {"ik", checkJson(publisher.ik, o.pose_source == "joint-states", ok)},
    };
    report["checks"]["ik"]["max_residual_m"] = publisher.max_residual_m;
    report["checks"]["ik"]["max_residual_rad"] = publisher.max_residual_rad;
    report["latency"] = received.latency.toJson();
    report["station"] = {{"steps", station.getNumSteps()},
                         {"skipped_cycles", clock.getNumSkipped()},
                         {"gripped", station.isGripped()},
                         {"grip_at_s", grip_ns < 0 ? -1.0 : (grip_ns - t0) * 1e-9},
                         {"hand_time_s", station.getHandTime_s()}};
    if (!loop_error.empty()) report["error"] = loop_error;
    report["ok"] = ok;
    if (!o.report.empty()) {
      std::ofstream out(o.report);
      out << report.dump(2) << "\n";
      if (!out) throw std::runtime_error("cannot write --report " + o.report);
    }
    std::cout << "haptictwin-ros2-peer: " << sent.wrenches << " wrenches and " << sent.poses
              << " poses sent, " << received.targets.passed + received.targets.failed
              << " targets received; checks " << (ok ? "passed" : "FAILED") << std::endl;
    if (!ok) std::cerr << "haptictwin-ros2-peer: " << report["checks"].dump() << "\n";
    if (!loop_error.empty()) {
      std::cerr << "haptictwin-ros2-peer: " << loop_error << "\n";
      return 2;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-ros2-peer: " << app::describeFailure(e) << "\n";
    return 2;
  }
}
