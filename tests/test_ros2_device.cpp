// Ros2HapticDevice against a ROS 2 side in the same process: a second DDS participant written
// with the plain Cyclone DDS C API and the generated message types, in this process's own test
// domain on the loopback configuration (CYCLONEDDS_URI from ctest). Waits are bounded (discovery
// and delivery: kWait, polling every millisecond); assertions are on what arrived.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dds_entity.hpp"
#include "dds_test_domain.hpp"
#include "geometry_msgs/msg/dds_/PoseStamped_.h"
#include "geometry_msgs/msg/dds_/WrenchStamped_.h"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/ros2/haptic_robot_kinematics.hpp"
#include "haptictwin/ros2/ros2_haptic_device.hpp"
#include "haptictwin/ros2/ros2_names.hpp"
#include "haptictwin/ros2/ros2_robot_description.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "ros2_messages.hpp"
#include "sensor_msgs/msg/dds_/JointState_.h"
#include "std_msgs/msg/dds_/String_.h"
#include "tf2_msgs/msg/dds_/TFMessage_.h"

namespace haptictwin {
namespace {

using detail::DdsEntity;
using detail::DdsQos;

/// Longest wait for discovery or a sample (loopback discovery takes well under a second).
constexpr auto kWait = std::chrono::seconds(5);
constexpr double kEps = std::numeric_limits<double>::epsilon();

// True once pred() holds, polling every millisecond for at most kWait.
bool waitFor(const std::function<bool()>& pred) {
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

builtin_interfaces_msg_dds__Time_ stamp(std::int32_t sec, std::uint32_t nanosec) {
  builtin_interfaces_msg_dds__Time_ t{};
  t.sec_ = sec;
  t.nanosec_ = nanosec;
  return t;
}

const Vector6d kWrench = (Vector6d() << 1.0, -2.0, 3.0, 0.4, -0.5, 0.6).finished();
const Eigen::Quaterniond kRotation(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
const Eigen::Vector3d kPosition(0.5, 0.1, 0.3);

class Ros2DeviceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config.domain_id = test::acquireTestDomain();
    config.pose_source = FlangePoseSource::kPoseStamped;
    ros = DdsEntity(dds_create_participant(config.domain_id, nullptr, nullptr));
    ASSERT_GT(ros.get(), 0) << dds_strretcode(ros.get());
  }

  // The twin: the excavator (scale 0.1), so that scaled lengths show in /tf.
  void makeDevice() {
    const BuiltinModel builtin = getBuiltinModel("excavator");
    twin = std::make_shared<const RobotModel>(loadBuiltinModel("excavator"));
    twin_urdf = makeRobotDescription(builtin.urdf, twin->getScale());
    device = std::make_unique<Ros2HapticDevice>(config, twin, twin_urdf, X_HR);
  }

  // What makeDevice() throws as std::invalid_argument ("" when it throws nothing).
  std::string makeDeviceRefusal() {
    try {
      makeDevice();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }

  dds_entity_t topic(const dds_topic_descriptor_t& descriptor, const std::string& ros_topic) {
    const dds_entity_t t = dds_create_topic(ros.get(), &descriptor,
                                            toDdsTopicName(ros_topic).c_str(), nullptr, nullptr);
    EXPECT_GT(t, 0) << dds_strretcode(t);
    return t;
  }
  dds_entity_t writer(const dds_topic_descriptor_t& descriptor, const std::string& ros_topic,
                      const DdsQos& qos = {}) {
    return detail::createWriter(ros.get(), topic(descriptor, ros_topic), qos, "test writer");
  }
  dds_entity_t reader(const dds_topic_descriptor_t& descriptor, const std::string& ros_topic,
                      const DdsQos& qos = {Ros2Reliability::kReliable, false, 16}) {
    return detail::createReader(ros.get(), topic(descriptor, ros_topic), qos, "test reader");
  }

  static bool matched(dds_entity_t writer) {
    dds_publication_matched_status_t status{};
    dds_get_publication_matched_status(writer, &status);
    return status.current_count > 0;
  }
  static bool readerMatched(dds_entity_t reader) {
    dds_subscription_matched_status_t status{};
    dds_get_subscription_matched_status(reader, &status);
    return status.current_count > 0;
  }

  void writeWrench(dds_entity_t w, const Vector6d& wrench, const char* frame,
                   builtin_interfaces_msg_dds__Time_ t = stamp(1, 2)) {
    geometry_msgs_msg_dds__WrenchStamped_ msg{};
    msg.header_.stamp_ = t;
    msg.header_.frame_id_ = const_cast<char*>(frame);
    msg.wrench_.force_ = {wrench[0], wrench[1], wrench[2]};
    msg.wrench_.torque_ = {wrench[3], wrench[4], wrench[5]};
    ASSERT_EQ(dds_write(w, &msg), DDS_RETCODE_OK);
  }
  void writePose(dds_entity_t w, const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                 const char* frame) {
    geometry_msgs_msg_dds__PoseStamped_ msg{};
    msg.header_.frame_id_ = const_cast<char*>(frame);
    msg.pose_.position_ = {p.x(), p.y(), p.z()};
    msg.pose_.orientation_ = {q.x(), q.y(), q.z(), q.w()};
    ASSERT_EQ(dds_write(w, &msg), DDS_RETCODE_OK);
  }

  // Pose and wrench writers (reliable), matched, and one pose (kPosition, kRotation) taken by
  // the device; returns the wrench writer (and the pose writer in `pose_writer`, if given).
  dds_entity_t startPoseAndWrench(dds_entity_t* pose_writer = nullptr) {
    const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic);
    const dds_entity_t wrench =
        writer(geometry_msgs_msg_dds__WrenchStamped__desc, config.wrench_topic);
    EXPECT_TRUE(waitFor([&] { return matched(pose) && matched(wrench); }));
    writePose(pose, kPosition, kRotation, "base");
    EXPECT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
    if (pose_writer != nullptr) *pose_writer = pose;
    return wrench;
  }

  // Polls until a fresh reading came (or kWait passed); returns whether one did.
  bool pollFresh(DeviceReading& reading) {
    return waitFor([&] {
      device->poll(monotonicNow_ns(), reading);
      return reading.fresh;
    });
  }

  // Takes every sample of `r` as T, calling f on each valid one; returns how many.
  template <typename T>
  static int takeAll(dds_entity_t r, const std::function<void(const T&)>& f) {
    int count = 0;
    void* sample = nullptr;
    dds_sample_info_t info;
    while (dds_take(r, &sample, &info, 1, 1) > 0) {
      if (info.valid_data) {
        f(*static_cast<const T*>(sample));
        ++count;
      }
      dds_return_loan(r, &sample, 1);
      sample = nullptr;
    }
    return count;
  }

  Ros2DeviceConfig config;
  DdsEntity ros;  // the ROS 2 side
  std::shared_ptr<const RobotModel> twin;
  std::string twin_urdf;
  Eigen::Isometry3d X_HR = Eigen::Translation3d(0.4, -0.2, 0.1) *
                           Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                           Eigen::Isometry3d::Identity();
  std::unique_ptr<Ros2HapticDevice> device;
};

TEST_F(Ros2DeviceTest, WrenchArrivesRotatedByThePose) {
  makeDevice();
  EXPECT_EQ(std::string(device->getName()), "ros2:" + std::to_string(config.domain_id));
  EXPECT_EQ(device->getDomainId(), config.domain_id);
  const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic,
                                   {Ros2Reliability::kBestEffort});
  const dds_entity_t wrench = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                     config.wrench_topic, {Ros2Reliability::kBestEffort});
  ASSERT_TRUE(waitFor([&] { return matched(pose) && matched(wrench); }));
  DeviceReading reading;
  device->poll(monotonicNow_ns(), reading);
  EXPECT_FALSE(reading.valid);
  EXPECT_EQ(reading.flags, 0u);
  writePose(pose, kPosition, kRotation, "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
  const std::int64_t before_ns = monotonicNow_ns();
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_TRUE(reading.valid);
  EXPECT_EQ(reading.flags, std::uint32_t{kDeviceReady});
  EXPECT_NE(reading.session_id, 0u);
  EXPECT_GE(reading.t_ns, before_ns);  // arrival time, on the loop's clock
  EXPECT_LE(reading.t_ns, monotonicNow_ns());
  const Eigen::Matrix3d R_HF = kRotation.toRotationMatrix();
  EXPECT_LE((reading.X_HF.linear() - R_HF).cwiseAbs().maxCoeff(), 4 * kEps);
  EXPECT_EQ(reading.X_HF.translation(), kPosition);
  // kFlange: F's axes rotated into H (a few ulps of a 3x3 product).
  Vector6d expected;
  expected << R_HF * kWrench.head<3>(), R_HF * kWrench.tail<3>();
  EXPECT_LE((reading.wrench_F_H - expected).cwiseAbs().maxCoeff(), 16 * kEps * 3.0);
  // Polled again with nothing new: not fresh, same values.
  device->poll(monotonicNow_ns(), reading);
  EXPECT_FALSE(reading.fresh);
  EXPECT_TRUE(reading.valid);
  const DeviceLinkStats stats = device->getLinkStats();
  EXPECT_EQ(stats.received, 1u);
  EXPECT_EQ(stats.rejected, 0u);
  EXPECT_EQ(device->describeConnectFailure(), "");
}

TEST_F(Ros2DeviceTest, BaseAxesWrenchIsTakenAsItIs) {
  config.wrench_axes = WrenchAxes::kBase;
  makeDevice();
  const dds_entity_t wrench = startPoseAndWrench();
  writeWrench(wrench, kWrench, "tool0");
  DeviceReading reading;
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_EQ(reading.wrench_F_H, kWrench);
}

TEST_F(Ros2DeviceTest, StalePoseMakesTheWrenchNotFresh) {
  makeDevice();
  const dds_entity_t wrench = startPoseAndWrench();
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().received == 1; }));
  // The loop's clock, max_pose_age_s after now: the pose is too old (it arrived before now).
  const auto age_ns = static_cast<std::int64_t>(config.max_pose_age_s * 1e9);
  DeviceReading reading;
  device->poll(monotonicNow_ns() + age_ns + 1, reading);
  EXPECT_TRUE(reading.valid);
  EXPECT_FALSE(reading.fresh);
}

TEST_F(Ros2DeviceTest, WrongWrenchFrameIsRefusedCountedAndNeverPolled) {
  makeDevice();
  const dds_entity_t wrench = startPoseAndWrench();
  writeWrench(wrench, kWrench, "ft_sensor_link");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().wrong_frame == 1; }));
  DeviceReading reading;
  device->poll(monotonicNow_ns(), reading);
  EXPECT_FALSE(reading.fresh);
  EXPECT_FALSE(reading.valid);
  EXPECT_EQ(reading.session_id, 0u);
  DeviceLinkStats stats = device->getLinkStats();
  EXPECT_EQ(stats.rejected, 1u);
  EXPECT_EQ(stats.received, 0u);
  const std::string why = device->describeConnectFailure();
  EXPECT_NE(why.find("'ft_sensor_link'"), std::string::npos) << why;
  EXPECT_NE(why.find("'tool0'"), std::string::npos) << why;
  EXPECT_NE(why.find("rt" + config.wrench_topic), std::string::npos) << why;
  EXPECT_NE(why.find("geometry_msgs::msg::dds_::WrenchStamped_"), std::string::npos) << why;
  // The option to set, and that the frame must be F whatever its name.
  EXPECT_NE(why.find("'tool0' (--ros2-sensor-frame) is expected"), std::string::npos) << why;
  EXPECT_NE(why.find("must be the flange F"), std::string::npos) << why;
  EXPECT_EQ(why.find("frame option"), std::string::npos) << why;

  // A good wrench, then a wrong-frame one with other values: the reading keeps the good one.
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  const Vector6d good = reading.wrench_F_H;
  writeWrench(wrench, -kWrench, "ft_sensor_link");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().wrong_frame == 2; }));
  device->poll(monotonicNow_ns(), reading);
  EXPECT_FALSE(reading.fresh);
  EXPECT_EQ(reading.wrench_F_H, good);
  EXPECT_EQ(device->getLinkStats().rejected, 2u);
}

TEST_F(Ros2DeviceTest, NonFiniteWrenchIsRefused) {
  makeDevice();
  const dds_entity_t wrench =
      writer(geometry_msgs_msg_dds__WrenchStamped__desc, config.wrench_topic);
  ASSERT_TRUE(waitFor([&] { return matched(wrench); }));
  Vector6d bad = kWrench;
  bad[4] = std::numeric_limits<double>::infinity();
  writeWrench(wrench, bad, "tool0");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().non_finite == 1; }));
  EXPECT_EQ(device->getLinkStats().received, 0u);
  EXPECT_EQ(device->getLinkStats().rejected, 1u);
}

TEST_F(Ros2DeviceTest, PoseInAnotherFrameOrNotAUnitQuaternionIsRefused) {
  makeDevice();
  const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic);
  ASSERT_TRUE(waitFor([&] { return matched(pose); }));
  writePose(pose, kPosition, kRotation, "world");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().wrong_frame == 1; }));
  const std::string why = device->describeConnectFailure();
  EXPECT_NE(why.find("'world'"), std::string::npos) << why;
  EXPECT_NE(why.find("'base' (--ros2-base-frame) is expected"), std::string::npos) << why;
  EXPECT_NE(why.find("base frame H"), std::string::npos) << why;
  // |q|^2 - 1 twice the tolerance: refused; half of it: normalised and taken.
  const double tolerance = Ros2HapticDevice::kMaxQuaternionNormSquaredError;
  writePose(pose, kPosition, Eigen::Quaterniond(std::sqrt(1 + 2 * tolerance), 0, 0, 0), "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().non_finite == 1; }));
  EXPECT_EQ(device->getLinkStats().poses_received, 0u);
  writePose(pose, kPosition, Eigen::Quaterniond(std::sqrt(1 + tolerance / 2), 0, 0, 0), "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
  EXPECT_EQ(device->getLinkStats().rejected, 2u);
}

TEST_F(Ros2DeviceTest, JointStatesGiveTheUr16eForwardKinematics) {
  config.pose_source = FlangePoseSource::kJointState;
  makeDevice();
  const RobotModel ur16e = loadHapticRobotModel(config.robot);
  const dds_entity_t joints =
      writer(sensor_msgs_msg_dds__JointState__desc, config.joint_state_topic);
  const dds_entity_t wrench =
      writer(geometry_msgs_msg_dds__WrenchStamped__desc, config.wrench_topic);
  ASSERT_TRUE(waitFor([&] { return matched(joints) && matched(wrench); }));
  // ur_robot_driver's order is not the chain's: reversed, and an extra joint.
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.3, -1.1, 1.4, -0.2, 0.9, -2.0).finished();
  std::vector<std::string> names = {"extra_joint"};
  std::vector<double> positions = {5.0};
  for (int j = 5; j >= 0; --j) {
    names.push_back(ur16e.getJoint(j).name);
    positions.push_back(q[j]);
  }
  const auto write = [&](std::size_t count) {
    std::vector<char*> pointers;
    for (std::string& n : names) pointers.push_back(n.data());
    sensor_msgs_msg_dds__JointState_ msg{};
    msg.name_ = {static_cast<std::uint32_t>(count), static_cast<std::uint32_t>(count),
                 pointers.data(), false};
    msg.position_ = {static_cast<std::uint32_t>(count), static_cast<std::uint32_t>(count),
                     positions.data(), false};
    ASSERT_EQ(dds_write(joints, &msg), DDS_RETCODE_OK);
  };
  write(names.size() - 1);  // lacks the first joint of the chain
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().missing_joints == 1; }));
  EXPECT_EQ(device->getLinkStats().poses_received, 0u);
  EXPECT_EQ(device->getLinkStats().rejected, 1u);
  const std::string why = device->describeConnectFailure();
  EXPECT_NE(why.find("1 publisher(s) matched but no valid sample came"), std::string::npos) << why;
  EXPECT_NE(why.find("lacked joint '" + ur16e.getJoint(0).name + "'"), std::string::npos) << why;
  EXPECT_NE(why.find("check --haptic-robot (and"), std::string::npos) << why;  // the options
  EXPECT_NE(why.find("sensor_msgs::msg::dds_::JointState_"), std::string::npos) << why;
  write(names.size());
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
  writeWrench(wrench, kWrench, "tool0");
  DeviceReading reading;
  ASSERT_TRUE(pollFresh(reading));
  // The model's own composition (calcX_RE: 6 joints and X_CE); the copy through the hand-off
  // buffer is exact, so a few ulps of the composition bound the difference.
  const Eigen::Isometry3d expected = ur16e.calcX_RE(q);
  EXPECT_LE((reading.X_HF.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 8 * 7 * kEps);
  const Eigen::Matrix3d R_HF = expected.linear();
  EXPECT_LE((reading.wrench_F_H.head<3>() - R_HF * kWrench.head<3>()).cwiseAbs().maxCoeff(),
            64 * kEps * 3.0);
}

TEST_F(Ros2DeviceTest, BestEffortReaderTakesBothReliableAndBestEffortPublishers) {
  makeDevice();
  const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic);
  const dds_entity_t best_effort = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                          config.wrench_topic, {Ros2Reliability::kBestEffort});
  ASSERT_TRUE(waitFor([&] { return matched(pose) && matched(best_effort); }));
  writePose(pose, kPosition, kRotation, "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
  DeviceReading reading;
  writeWrench(best_effort, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  const std::uint64_t first_session = reading.session_id;
  // The driver restarts as a reliable publisher (one publisher at a time: see below). Local
  // entities are unmatched by the deletion itself.
  ASSERT_EQ(dds_delete(best_effort), DDS_RETCODE_OK);
  const dds_entity_t reliable = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                       config.wrench_topic, {Ros2Reliability::kReliable});
  ASSERT_TRUE(waitFor([&] { return matched(reliable); }));
  writeWrench(reliable, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_EQ(device->getLinkStats().received, 2u);
  // Another publisher is another session (a restarted driver makes the node start over).
  EXPECT_NE(reading.session_id, first_session);
  EXPECT_NE(reading.session_id, 0u);
  writeWrench(reliable, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_EQ(device->getLinkStats().received, 3u);
  EXPECT_EQ(device->getLinkStats().multiple_publishers, 0u);
}

TEST_F(Ros2DeviceTest, TwoWrenchPublishersAreASensorFaultAndSaySo) {
  makeDevice();
  const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic);
  const dds_entity_t driver = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                     config.wrench_topic, {Ros2Reliability::kBestEffort});
  const dds_entity_t idle = writer(geometry_msgs_msg_dds__WrenchStamped__desc, config.wrench_topic,
                                   {Ros2Reliability::kBestEffort});
  ASSERT_TRUE(waitFor([&] { return matched(pose) && matched(driver) && matched(idle); }));
  writePose(pose, kPosition, kRotation, "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
  // One at a time (the reader keeps the last sample only).
  writeWrench(driver, kWrench, "tool0");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().multiple_publishers == 1; }));
  writeWrench(idle, Vector6d::Zero(), "tool0");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().multiple_publishers == 2; }));
  DeviceReading reading;
  device->poll(monotonicNow_ns(), reading);
  EXPECT_FALSE(reading.fresh);
  EXPECT_NE(reading.flags & kSensorFault, 0u);
  EXPECT_EQ(reading.session_id, 0u);  // neither sample was taken
  DeviceLinkStats stats = device->getLinkStats();
  EXPECT_EQ(stats.received, 0u);
  EXPECT_EQ(stats.rejected, 2u);
  const std::string why = device->describeConnectFailure();
  EXPECT_NE(why.find("2 publishers on " + config.wrench_topic), std::string::npos) << why;
  EXPECT_NE(why.find("exactly one sensor must publish"), std::string::npos) << why;
  // The idle one goes: the next sample is taken and the fault clears.
  ASSERT_EQ(dds_delete(idle), DDS_RETCODE_OK);
  writeWrench(driver, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_EQ(reading.flags, std::uint32_t{kDeviceReady});
  EXPECT_NE(reading.session_id, 0u);
  EXPECT_EQ(device->getLinkStats().received, 1u);
  EXPECT_EQ(device->describeConnectFailure(), "");
}

TEST_F(Ros2DeviceTest, PollWritesTheReadingOnlyWithANewWrench) {
  makeDevice();
  dds_entity_t pose = 0;
  const dds_entity_t wrench = startPoseAndWrench(&pose);
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().received == 1; }));
  // A newer pose after the wrench: the wrench stays rotated by, and paired with, the pose
  // newest at its arrival.
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()));
  writePose(pose, -kPosition, turned, "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 2; }));
  DeviceReading reading;
  device->poll(monotonicNow_ns(), reading);
  ASSERT_TRUE(reading.fresh);
  const Eigen::Matrix3d R_HF = kRotation.toRotationMatrix();
  EXPECT_EQ(reading.X_HF.translation(), kPosition);
  Vector6d expected;
  expected << R_HF * kWrench.head<3>(), R_HF * kWrench.tail<3>();
  EXPECT_LE((reading.wrench_F_H - expected).cwiseAbs().maxCoeff(), 16 * kEps * 3.0);
  // Polled again with no new wrench (a third pose meanwhile): the reading is left as it is.
  writePose(pose, kPosition, turned, "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 3; }));
  const Vector6d sentinel = Vector6d::Constant(-123.0);
  const Eigen::Isometry3d X_sentinel(Eigen::Translation3d(7.0, 8.0, 9.0));
  reading.wrench_F_H = sentinel;
  reading.X_HF = X_sentinel;
  reading.t_ns = -5;
  device->poll(monotonicNow_ns(), reading);
  EXPECT_FALSE(reading.fresh);
  EXPECT_TRUE(reading.valid);
  EXPECT_EQ(reading.wrench_F_H, sentinel);
  EXPECT_EQ(reading.X_HF.matrix(), X_sentinel.matrix());
  EXPECT_EQ(reading.t_ns, -5);
}

TEST_F(Ros2DeviceTest, AWrenchBeforeAnyPoseIsNeverFresh) {
  makeDevice();
  const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic);
  const dds_entity_t wrench =
      writer(geometry_msgs_msg_dds__WrenchStamped__desc, config.wrench_topic);
  ASSERT_TRUE(waitFor([&] { return matched(pose) && matched(wrench); }));
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().received == 1; }));
  writePose(pose, kPosition, kRotation, "base");
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().poses_received == 1; }));
  // Valid now, but the wrench was not rotated by any pose: not a sample to render.
  DeviceReading reading;
  device->poll(monotonicNow_ns(), reading);
  EXPECT_TRUE(reading.valid);
  EXPECT_FALSE(reading.fresh);
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_EQ(reading.X_HF.translation(), kPosition);
}

TEST_F(Ros2DeviceTest, ADriverSilentForTheReconnectTimeoutEndsItsSession) {
  config.reconnect_timeout_s = 0.5;
  makeDevice();
  const dds_entity_t wrench = startPoseAndWrench();
  writeWrench(wrench, kWrench, "tool0");
  DeviceReading reading;
  ASSERT_TRUE(pollFresh(reading));
  const std::uint64_t session = reading.session_id;
  ASSERT_NE(session, 0u);
  const std::int64_t arrived_ns = reading.t_ns;
  const auto timeout_ns = static_cast<std::int64_t>(config.reconnect_timeout_s * 1e9);
  // The loop's clock (simulated): at the timeout the session holds; past it, it ended.
  device->poll(arrived_ns + timeout_ns, reading);
  EXPECT_EQ(reading.session_id, session);
  device->poll(arrived_ns + timeout_ns + 1, reading);
  EXPECT_EQ(reading.session_id, 0u);
  EXPECT_FALSE(reading.fresh);
  EXPECT_TRUE(reading.valid);  // as over UDP: the node sees the session change and starts over
  // The driver speaks again: its session again, a fresh sample.
  writeWrench(wrench, kWrench, "tool0");
  ASSERT_TRUE(pollFresh(reading));
  EXPECT_EQ(reading.session_id, session);
}

TEST_F(Ros2DeviceTest, JointStatesRefuseABaseFrameThatIsNotTheModelsBase) {
  config.pose_source = FlangePoseSource::kJointState;
  config.base_frame = "base_link";  // ur_description's base_link: yawed by pi from the DH base
  std::string why = makeDeviceRefusal();
  EXPECT_NE(why.find("base_frame 'base_link'"), std::string::npos) << why;
  EXPECT_NE(why.find("set base_frame to 'base'"), std::string::npos) << why;
  // A URDF file: its base link's name.
  const std::string file = ::testing::TempDir() + "haptictwin_ros2_scara.urdf";
  {
    std::ofstream out(file);
    out << getBuiltinModel("scara").urdf;
  }
  config.robot.model = file;
  config.base_frame = "base";
  const std::string scara_base = loadHapticRobotModel(config.robot).getBaseLink();
  ASSERT_NE(scara_base, "base");
  why = makeDeviceRefusal();
  EXPECT_NE(why.find("base_frame 'base'"), std::string::npos) << why;
  EXPECT_NE(why.find("set base_frame to '" + scara_base + "'"), std::string::npos) << why;
  config.base_frame = scara_base;
  EXPECT_NO_THROW(makeDevice());
  std::remove(file.c_str());
}

// Whether signal `signal` is blocked in the thread `tid` of this process (/proc: SigBlk).
bool blockedIn(const std::string& tid, int signal) {
  std::ifstream status("/proc/self/task/" + tid + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("SigBlk:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (signal - 1)) & 1u;
    }
  }
  return false;
}

TEST_F(Ros2DeviceTest, IoThreadsBlockSignalsAndTheCallersMaskIsKept) {
  sigset_t before, after;
  pthread_sigmask(SIG_SETMASK, nullptr, &before);
  makeDevice();
  pthread_sigmask(SIG_SETMASK, nullptr, &after);
  for (const int signal : {SIGTERM, SIGINT, SIGHUP}) {
    EXPECT_EQ(sigismember(&after, signal), sigismember(&before, signal)) << signal;
  }
  int io_threads = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    std::getline(comm, name);
    if (name != "ht-ros2-recv" && name != "ht-ros2-pub") continue;
    ++io_threads;
    const std::string tid = task.path().filename().string();
    EXPECT_TRUE(blockedIn(tid, SIGTERM)) << name;
    EXPECT_TRUE(blockedIn(tid, SIGINT)) << name;
  }
  EXPECT_EQ(io_threads, 2);
}

TEST_F(Ros2DeviceTest, ReliableReaderMatchesNoBestEffortPublisherAndSaysSo) {
  config.wrench_reliability = Ros2Reliability::kReliable;
  makeDevice();
  const dds_entity_t best_effort = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                          config.wrench_topic, {Ros2Reliability::kBestEffort});
  const dds_entity_t reliable = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                       config.wrench_topic, {Ros2Reliability::kReliable});
  // Both writers are discovered together (one participant): once the reliable one matched, the
  // best-effort one would have too.
  ASSERT_TRUE(waitFor([&] { return matched(reliable); }));
  EXPECT_FALSE(matched(best_effort));
  dds_delete(reliable);
  ASSERT_TRUE(waitFor([&] {
    return device->describeConnectFailure().find("no publisher matched") != std::string::npos;
  }));
  const std::string why = device->describeConnectFailure();
  EXPECT_NE(why.find("domain " + std::to_string(config.domain_id)), std::string::npos) << why;
  EXPECT_NE(why.find("ROS_DOMAIN_ID"), std::string::npos) << why;
  EXPECT_NE(why.find("CYCLONEDDS_URI"), std::string::npos) << why;
  EXPECT_NE(why.find("best-effort"), std::string::npos) << why;
}

// A command in `state` with a pose and the twin's joints.
DeviceCommand makeCommand(NodeState state, const Eigen::Isometry3d& X_HF, int n, double q0) {
  DeviceCommand command;
  command.state = state;
  command.X_HF_setpoint = X_HF;
  command.num_joints = n;
  for (int i = 0; i < n; ++i) {
    command.q[static_cast<std::size_t>(i)] = q0 + 0.1 * i;
    command.qd[static_cast<std::size_t>(i)] = -0.2 * i;
  }
  return command;
}

TEST_F(Ros2DeviceTest, TargetsCarryTheBaseFrameTheCommandsPoseAndTheWrenchStamp) {
  makeDevice();
  const dds_entity_t target = reader(geometry_msgs_msg_dds__PoseStamped__desc, config.target_topic);
  const dds_entity_t wrench = startPoseAndWrench();
  ASSERT_TRUE(waitFor([&] { return readerMatched(target); }));
  const int n = twin->getNumJoints();
  Eigen::Isometry3d X = Eigen::Translation3d(0.3, 0.2, 0.5) * kRotation;
  // Connecting: the setpoint is not valid, nothing is published.
  device->send(monotonicNow_ns(), makeCommand(NodeState::kConnecting, X, n, 0.0));
  writeWrench(wrench, kWrench, "tool0", stamp(17, 123456789));
  DeviceReading reading;
  ASSERT_TRUE(pollFresh(reading));
  const NodeState states[] = {NodeState::kRamping, NodeState::kTaring, NodeState::kRendering,
                              NodeState::kFrozen, NodeState::kStopping};
  for (const NodeState state : states) {
    device->send(monotonicNow_ns(), makeCommand(state, X, n, 0.0));
  }
  std::vector<geometry_msgs_msg_dds__PoseStamped_> got;
  std::vector<std::string> frames;
  ASSERT_TRUE(waitFor([&] {
    takeAll<geometry_msgs_msg_dds__PoseStamped_>(target, [&](const auto& m) {
      got.push_back(m);
      frames.push_back(m.header_.frame_id_);
    });
    return got.size() >= 5;
  }));
  ASSERT_EQ(got.size(), 5u);  // none while connecting
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(frames[i], "base");
    EXPECT_EQ(got[i].header_.stamp_.sec_, 17);
    EXPECT_EQ(got[i].header_.stamp_.nanosec_, 123456789u);
    const Eigen::Isometry3d sent = detail::toIsometry(got[i].pose_);
    EXPECT_EQ(sent.translation(), X.translation());
    EXPECT_LE((sent.linear() - X.linear()).cwiseAbs().maxCoeff(), 8 * kEps);
  }
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().sent == 5; }));
  EXPECT_EQ(device->getLinkStats().send_errors, 0u);
}

TEST_F(Ros2DeviceTest, LateTransientLocalReaderGetsTheRobotDescription) {
  makeDevice();
  const dds_entity_t description = reader(std_msgs_msg_dds__String__desc, config.description_topic,
                                          {Ros2Reliability::kReliable, true, 1});
  std::string got;
  ASSERT_TRUE(waitFor([&] {
    takeAll<std_msgs_msg_dds__String_>(description, [&](const auto& m) { got = m.data_; });
    return !got.empty();
  }));
  EXPECT_EQ(got, twin_urdf);
}

TEST_F(Ros2DeviceTest, TwinJointStatesAndTfPlaceEveryLinkInTheBaseFrame) {
  config.viewer_rate_hz = 0.0;  // every command
  makeDevice();
  const dds_entity_t joints =
      reader(sensor_msgs_msg_dds__JointState__desc, config.twin_joint_state_topic);
  const dds_entity_t tf = reader(tf2_msgs_msg_dds__TFMessage__desc, config.tf_topic);
  ASSERT_TRUE(waitFor([&] { return readerMatched(joints) && readerMatched(tf); }));
  const int n = twin->getNumJoints();
  const DeviceCommand command = makeCommand(NodeState::kConnecting, X_HR, n, 0.3);
  device->send(monotonicNow_ns(), command);

  std::vector<std::string> names;
  std::vector<double> q, qd;
  std::map<std::string, Eigen::Isometry3d> frames;
  std::set<std::string> parents;
  ASSERT_TRUE(waitFor([&] {
    takeAll<sensor_msgs_msg_dds__JointState_>(joints, [&](const auto& m) {
      for (std::uint32_t i = 0; i < m.name_._length; ++i) names.push_back(m.name_._buffer[i]);
      q.assign(m.position_._buffer, m.position_._buffer + m.position_._length);
      qd.assign(m.velocity_._buffer, m.velocity_._buffer + m.velocity_._length);
    });
    takeAll<tf2_msgs_msg_dds__TFMessage_>(tf, [&](const auto& m) {
      for (std::uint32_t i = 0; i < m.transforms_._length; ++i) {
        const auto& t = m.transforms_._buffer[i];
        parents.insert(t.header_.frame_id_);
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = detail::toQuaternion(t.transform_.rotation_).toRotationMatrix();
        X.translation() << t.transform_.translation_.x_, t.transform_.translation_.y_,
            t.transform_.translation_.z_;
        frames[t.child_frame_id_] = X;
      }
    });
    return !names.empty() && !frames.empty();
  }));
  ASSERT_EQ(names.size(), static_cast<std::size_t>(n));
  Eigen::VectorXd q_twin(n);
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(names[static_cast<std::size_t>(i)], twin->getJoint(i).name);
    EXPECT_EQ(q[static_cast<std::size_t>(i)], command.q[static_cast<std::size_t>(i)]);
    EXPECT_EQ(qd[static_cast<std::size_t>(i)], command.qd[static_cast<std::size_t>(i)]);
    q_twin[i] = command.q[static_cast<std::size_t>(i)];
  }
  // One frame per URDF link (what RViz2's RobotModel display draws), prefixed, in H.
  std::set<std::string> expected_children;
  const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDF(twin_urdf);
  ASSERT_TRUE(parsed);
  for (const auto& [name, link] : parsed->links_) {
    expected_children.insert(config.tf_prefix + name);
  }
  std::set<std::string> children;
  for (const auto& [name, X] : frames) children.insert(name);
  EXPECT_EQ(children, expected_children);
  EXPECT_EQ(parents, std::set<std::string>{config.base_frame});
  // The base link at X_HR; the tip link at X_HR * X_RE(q) (the model's own FK, an independent
  // path from the links' placement), to rounding of a few compositions of the reach (m).
  const Eigen::Isometry3d& X_H_base = frames.at(config.tf_prefix + twin->getBaseLink());
  EXPECT_LE((X_H_base.matrix() - X_HR.matrix()).cwiseAbs().maxCoeff(), 8 * kEps);
  const Eigen::Isometry3d X_H_tip = X_HR * twin->calcX_RE(q_twin);
  const Eigen::Isometry3d& X_tip = frames.at(config.tf_prefix + twin->getTipLink());
  EXPECT_LE((X_tip.matrix() - X_H_tip.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  // The counter follows the write that delivered the sample.
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().viewer_published == 2; }));
  EXPECT_EQ(device->getLinkStats().sent, 0u);  // connecting: no target
}

TEST_F(Ros2DeviceTest, ViewerTopicsAtMostViewerRate) {
  config.viewer_rate_hz = 100.0;
  makeDevice();
  const int n = twin->getNumJoints();
  // 50 commands 1 ms apart on the loop's clock: viewer messages at 0, 10, 20, 30 and 40 ms.
  const std::int64_t t0 = monotonicNow_ns();
  for (int k = 0; k < 50; ++k) {
    device->send(t0 + k * 1'000'000, makeCommand(NodeState::kRendering, X_HR, n, 0.0));
  }
  ASSERT_TRUE(waitFor([&] { return device->getLinkStats().sent == 50; }));
  EXPECT_EQ(device->getLinkStats().viewer_published, 2u * 5u);
}

TEST_F(Ros2DeviceTest, PollAndSendAllocateNothing) {
  makeDevice();
  const dds_entity_t pose = writer(geometry_msgs_msg_dds__PoseStamped__desc, config.pose_topic);
  const dds_entity_t wrench = writer(geometry_msgs_msg_dds__WrenchStamped__desc,
                                     config.wrench_topic, {Ros2Reliability::kBestEffort});
  ASSERT_TRUE(waitFor([&] { return matched(pose) && matched(wrench); }));
  // The ROS side publishes on its own thread while this thread runs the loop's calls.
  std::atomic<bool> done{false};
  std::thread sensor([&] {
    while (!done.load()) {
      writePose(pose, kPosition, kRotation, "base");
      writeWrench(wrench, kWrench, "tool0");
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  const int n = twin->getNumJoints();
  const DeviceCommand command = makeCommand(NodeState::kRendering, X_HR, n, 0.0);
  DeviceReading reading;
  std::uint64_t allocations = 0, cycles = 0, fresh = 0;
  const auto deadline = std::chrono::steady_clock::now() + kWait;
  while ((fresh < 200 || cycles < 1000) && std::chrono::steady_clock::now() < deadline) {
    const std::uint64_t before = getThreadAllocationCount();
    device->poll(monotonicNow_ns(), reading);
    device->send(monotonicNow_ns(), command);
    allocations += getThreadAllocationCount() - before;
    fresh += reading.fresh ? 1 : 0;
    ++cycles;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  done.store(true);
  sensor.join();
  EXPECT_GE(fresh, 200u);
  EXPECT_EQ(allocations, 0u) << "over " << cycles << " cycles";
  ASSERT_TRUE(waitFor([&] {
    const DeviceLinkStats stats = device->getLinkStats();
    return stats.sent + stats.send_errors == cycles;
  }));
  EXPECT_GT(device->getLinkStats().sent, 0u);
}

// No --ros2-domain: the device takes ROS_DOMAIN_ID, and getDomainId() (the report's) says which.
TEST_F(Ros2DeviceTest, WithoutADomainTheDeviceTakesRosDomainId) {
  const int domain = config.domain_id;
  ASSERT_EQ(setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1), 0);
  config.domain_id = -1;
  const std::string refusal = makeDeviceRefusal();
  unsetenv("ROS_DOMAIN_ID");
  ASSERT_EQ(refusal, "");
  EXPECT_EQ(device->getDomainId(), domain);
  EXPECT_EQ(std::string(device->getName()), "ros2:" + std::to_string(domain));
}

TEST(Ros2DeviceDomain, AParticipantThatCannotBeCreatedNamesTheDomainAndCycloneUri) {
  // Cyclone reads CYCLONEDDS_URI when the domain is first created in this process.
  ASSERT_EQ(setenv("CYCLONEDDS_URI", "file:///nonexistent/cyclonedds.xml", 1), 0);
  Ros2DeviceConfig config;
  config.domain_id = test::acquireTestDomain();
  const auto twin = std::make_shared<const RobotModel>(loadBuiltinModel("scara"));
  try {
    Ros2HapticDevice device(config, twin, getBuiltinModel("scara").urdf,
                            Eigen::Isometry3d::Identity());
    FAIL() << "created a participant with a configuration that does not exist";
  } catch (const std::runtime_error& e) {
    const std::string why = e.what();
    EXPECT_NE(why.find("domain " + std::to_string(config.domain_id)), std::string::npos) << why;
    EXPECT_NE(why.find("CYCLONEDDS_URI ('file:///nonexistent/cyclonedds.xml'"), std::string::npos)
        << why;
  }
}

}  // namespace
}  // namespace haptictwin
