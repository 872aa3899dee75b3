// Threads (docs/ros2.md "Real time"): the loop's thread only reads a TripleBuffer in poll() and
// pushes to an SpscRing and an eventfd in send(). A receive thread waits on a DDS waitset (a read
// condition per subscription, a guard condition to stop) and takes every sample: one producer
// for the TripleBuffer whatever Cyclone thread delivered the data (samples from a writer in this
// process are delivered in the writer's own thread), and no work of ours on Cyclone's receive
// threads. A publisher thread sleeps on the eventfd and writes the targets and the viewer topics.
#include "haptictwin/ros2/ros2_haptic_device.hpp"

#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>

#include "dds_entity.hpp"
#include "geometry_msgs/msg/dds_/PoseStamped_.h"
#include "geometry_msgs/msg/dds_/WrenchStamped_.h"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/spsc_ring.hpp"
#include "haptictwin/ros2/haptic_robot_kinematics.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "haptictwin/ros2/ros2_names.hpp"
#include "haptictwin/visual/triple_buffer.hpp"
#include "ros2_messages.hpp"
#include "sensor_msgs/msg/dds_/JointState_.h"
#include "std_msgs/msg/dds_/String_.h"
#include "twin_viewer_messages.hpp"

namespace haptictwin {
namespace {

using detail::DdsEntity;

// What the receive thread hands to poll(): plain data (TripleBuffer copies it).
struct Snapshot {
  // The newest accepted wrench, rotated once at its arrival with the pose newest then, and that
  // pose: the sample poll() hands over (a newer pose never re-rotates an older wrench).
  std::array<double, 6> wrench_F_H{};           // [N; N m], in H
  std::array<double, 16> X_HF{};                // column-major 4x4 (m)
  std::uint64_t wrench_count = 0;               // wrench samples accepted so far
  std::int64_t wrench_t_ns = 0, pose_t_ns = 0;  // arrival, CLOCK_MONOTONIC
  builtin_interfaces_msg_dds__Time_ wrench_stamp{};
  std::uint64_t session_id = 0;  // the wrench publisher's instance handle
  bool has_wrench = false, has_pose = false;
  bool wrench_posed = false;         // a pose had been accepted when the newest wrench arrived
  bool multiple_publishers = false;  // more than one publisher matched on the wrench topic
};

// What send() hands to the publisher thread.
struct CommandRecord {
  std::int64_t now_ns = 0;
  std::array<double, 16> X_HF_setpoint{};  // column-major 4x4 (m)
  NodeState state = NodeState::kConnecting;
  int num_joints = 0;
  std::array<double, DeviceCommand::kMaxJoints> q{}, qd{};
  builtin_interfaces_msg_dds__Time_ stamp{};  // of the newest wrench handed to the loop
};

const char* frameOf(const std_msgs_msg_dds__Header_& header) {
  return header.frame_id_ == nullptr ? "" : header.frame_id_;
}

// Starts an I/O thread named `name` (top, gdb) with every signal blocked from its first
// instruction: the mask is set around the creation (a new thread inherits it) and restored
// after, so that a SIGTERM or SIGINT meant for the node never lands on it.
template <typename Body>
std::thread startIoThread(const char* name, Body body) {
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &previous);
  std::thread thread(std::move(body));
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  pthread_setname_np(thread.native_handle(), name);
  return thread;
}

// One subscription's health, for describeConnectFailure().
struct SubscriptionHealth {
  std::atomic<std::uint64_t> accepted{0}, refused{0};
  mutable std::mutex mutex;  // guards last_wrong_frame (I/O thread writes, diagnostics read)
  std::string last_wrong_frame;
};

}  // namespace

struct Ros2HapticDevice::Impl {
  Ros2DeviceConfig config;
  int domain = 0;
  std::string name, uri;
  std::shared_ptr<const RobotModel> twin;
  std::unique_ptr<HapticRobotKinematics> kinematics;  // kJointState only

  DdsEntity participant;
  dds_entity_t wrench_reader = 0, pose_reader = 0, target_writer = 0, joint_state_writer = 0,
               tf_writer = 0, description_writer = 0;
  std::string wrench_type, pose_type;  // DDS type names, from the descriptors
  DdsEntity waitset, stop_condition;
  int event_fd = -1;

  // Receive thread only.
  Snapshot building;
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  TripleBuffer<Snapshot> snapshots;

  // Loop thread only.
  std::int64_t max_pose_age_ns = 0, reconnect_timeout_ns = 0;
  Snapshot latest;
  std::uint64_t polled_wrench_count = 0;
  builtin_interfaces_msg_dds__Time_ handed_stamp{};
  SpscRing<CommandRecord> commands{Ros2HapticDevice::kCommandRingCapacity};

  // Publisher thread only.
  std::unique_ptr<detail::TwinViewerMessages> viewer;
  std::int64_t viewer_period_ns = 0, last_viewer_ns = 0;
  bool viewer_published_once = false;

  std::atomic<bool> stopping{false};
  std::thread receiver, publisher;

  std::atomic<std::uint64_t> received{0}, rejected{0}, poses_received{0}, wrong_frame{0},
      missing_joints{0}, non_finite{0}, multiple_publishers{0}, viewer_published{0}, sent{0},
      send_errors{0};
  SubscriptionHealth wrench_health, pose_health;
  mutable std::mutex missing_mutex;
  std::string last_missing_joint;

  ~Impl() { stop(); }

  void stop() {
    stopping.store(true);
    if (stop_condition.get() > 0) dds_set_guardcondition(stop_condition.get(), true);
    wake();
    if (receiver.joinable()) receiver.join();
    if (publisher.joinable()) publisher.join();
    if (event_fd >= 0) ::close(event_fd);
    event_fd = -1;
  }

  void wake() noexcept {
    if (event_fd < 0) return;
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(event_fd, &one, sizeof(one));
  }

  dds_entity_t createTopic(const dds_topic_descriptor_t& descriptor, const std::string& field,
                           const std::string& ros_topic) {
    const std::string dds_topic = toDdsTopicName(ros_topic);
    return detail::checkDdsEntity(
        dds_create_topic(participant.get(), &descriptor, dds_topic.c_str(), nullptr, nullptr),
        "creating DDS topic '" + dds_topic + "' (" + field + ", type " + descriptor.m_typename +
            ")");
  }

  // Counts a refusal: the reason's counter last (sequentially consistent), so that whoever sees
  // it also sees the totals and the diagnostics recorded before it.
  void refuse(std::atomic<std::uint64_t>& reason, SubscriptionHealth& health) {
    health.refused.fetch_add(1);
    rejected.fetch_add(1);
    reason.fetch_add(1);
  }

  void refuseFrame(SubscriptionHealth& health, const char* frame) {
    {
      std::lock_guard<std::mutex> lock(health.mutex);
      if (health.last_wrong_frame != frame) health.last_wrong_frame = frame;
    }
    refuse(wrong_frame, health);
  }

  // ---- Receive thread ---------------------------------------------------------------------

  void publishSnapshot() { snapshots.write(building); }

  // Whether more than one publisher is matched on the wrench topic now; hands a change to poll().
  bool updateMultiplePublishers() {
    dds_subscription_matched_status_t matched{};
    dds_get_subscription_matched_status(wrench_reader, &matched);
    const bool multiple = matched.current_count > 1;
    if (multiple != building.multiple_publishers) {
      building.multiple_publishers = multiple;
      publishSnapshot();
    }
    return multiple;
  }

  static Vector6d rotateWrench(const Eigen::Matrix3d& R_HF, const Vector6d& wrench_F_F) {
    Vector6d out;
    out.head<3>() = R_HF * wrench_F_F.head<3>();
    out.tail<3>() = R_HF * wrench_F_F.tail<3>();
    return out;
  }

  void takeWrench(const geometry_msgs_msg_dds__WrenchStamped_& msg, const dds_sample_info_t& info,
                  std::int64_t now_ns) {
    // Two sensors would alternate the session (the node restarting on every sample): none taken.
    if (updateMultiplePublishers()) return refuse(multiple_publishers, wrench_health);
    const char* frame = frameOf(msg.header_);
    if (config.sensor_frame != frame) return refuseFrame(wrench_health, frame);
    const Vector6d wrench = detail::toVector6d(msg.wrench_);
    if (!wrench.allFinite()) return refuse(non_finite, wrench_health);
    const Vector6d wrench_F_H =
        config.wrench_axes == WrenchAxes::kFlange ? rotateWrench(X_HF.linear(), wrench) : wrench;
    std::copy(wrench_F_H.data(), wrench_F_H.data() + 6, building.wrench_F_H.begin());
    std::copy(X_HF.data(), X_HF.data() + 16, building.X_HF.begin());
    building.wrench_posed = building.has_pose;
    building.wrench_count++;
    building.wrench_t_ns = now_ns;
    building.wrench_stamp = msg.header_.stamp_;
    building.session_id = info.publication_handle;
    building.has_wrench = true;
    wrench_health.accepted.fetch_add(1);
    received.fetch_add(1);
    publishSnapshot();
  }

  void acceptPose(const Eigen::Isometry3d& pose, std::int64_t now_ns) {
    X_HF = pose;
    building.pose_t_ns = now_ns;
    building.has_pose = true;
    pose_health.accepted.fetch_add(1);
    poses_received.fetch_add(1);
    publishSnapshot();
  }

  void takeJointState(const sensor_msgs_msg_dds__JointState_& msg, std::int64_t now_ns) {
    Eigen::Isometry3d pose;
    std::string missing;
    switch (kinematics->calcX_HF(msg.name_._buffer, msg.name_._length, msg.position_._buffer,
                                 msg.position_._length, pose, &missing)) {
      case HapticRobotKinematics::Result::kOk:
        return acceptPose(pose, now_ns);
      case HapticRobotKinematics::Result::kMissingJoint: {
        {
          std::lock_guard<std::mutex> lock(missing_mutex);
          last_missing_joint = missing;
        }
        return refuse(missing_joints, pose_health);
      }
      case HapticRobotKinematics::Result::kNonFinite:
        return refuse(non_finite, pose_health);
    }
  }

  void takePoseStamped(const geometry_msgs_msg_dds__PoseStamped_& msg, std::int64_t now_ns) {
    const char* frame = frameOf(msg.header_);
    if (config.base_frame != frame) return refuseFrame(pose_health, frame);
    const Eigen::Quaterniond q = detail::toQuaternion(msg.pose_.orientation_);
    const Eigen::Vector3d p(msg.pose_.position_.x_, msg.pose_.position_.y_, msg.pose_.position_.z_);
    const bool finite = p.allFinite() && q.coeffs().allFinite();
    if (!finite ||
        std::abs(q.squaredNorm() - 1.0) > Ros2HapticDevice::kMaxQuaternionNormSquaredError) {
      return refuse(non_finite, pose_health);
    }
    acceptPose(detail::toIsometry(msg.pose_), now_ns);
  }

  // Takes every sample waiting in `reader`, one at a time (keep-last 1: at most one waits).
  template <typename Handle>
  void drain(dds_entity_t reader, Handle&& handle) {
    void* sample = nullptr;
    dds_sample_info_t info;
    while (dds_take(reader, &sample, &info, 1, 1) > 0) {
      if (info.valid_data) handle(sample, info, monotonicNow_ns());
      dds_return_loan(reader, &sample, 1);
      sample = nullptr;
    }
  }

  void receiveLoop() {
    while (!stopping.load()) {
      dds_waitset_wait(waitset.get(), nullptr, 0, DDS_INFINITY);
      if (stopping.load()) break;
      updateMultiplePublishers();  // also when a publisher left or came without a sample
      drain(wrench_reader, [this](void* s, const dds_sample_info_t& info, std::int64_t t) {
        takeWrench(*static_cast<const geometry_msgs_msg_dds__WrenchStamped_*>(s), info, t);
      });
      drain(pose_reader, [this](void* s, const dds_sample_info_t&, std::int64_t t) {
        if (config.pose_source == FlangePoseSource::kJointState) {
          takeJointState(*static_cast<const sensor_msgs_msg_dds__JointState_*>(s), t);
        } else {
          takePoseStamped(*static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(s), t);
        }
      });
    }
  }

  // ---- Publisher thread -------------------------------------------------------------------

  void countWrite(dds_return_t rc, std::atomic<std::uint64_t>& ok) {
    (rc == DDS_RETCODE_OK ? ok : send_errors).fetch_add(1);
  }

  void publish(const CommandRecord& record) {
    if (record.state != NodeState::kConnecting) {
      geometry_msgs_msg_dds__PoseStamped_ target{};
      target.header_.stamp_ = record.stamp;
      target.header_.frame_id_ = config.base_frame.data();
      Eigen::Isometry3d X;
      X.matrix() = Eigen::Map<const Eigen::Matrix4d>(record.X_HF_setpoint.data());
      detail::setPose(X, target.pose_);
      countWrite(dds_write(target_writer, &target), sent);
    }
    if (record.num_joints != viewer->getNumJoints()) return;
    const bool due = viewer_period_ns == 0 || !viewer_published_once ||
                     record.now_ns - last_viewer_ns >= viewer_period_ns;
    if (!due) return;
    viewer_published_once = true;
    last_viewer_ns = record.now_ns;
    viewer->update(record.q.data(), record.qd.data(), detail::realtimeStamp());
    countWrite(dds_write(joint_state_writer, &viewer->getJointState()), viewer_published);
    countWrite(dds_write(tf_writer, &viewer->getTf()), viewer_published);
  }

  void publishLoop() {
    pollfd wait{event_fd, POLLIN, 0};
    CommandRecord record;
    while (true) {
      const int ready = ::poll(&wait, 1, -1);
      if (ready < 0 && errno != EINTR) break;
      std::uint64_t count = 0;
      [[maybe_unused]] const ssize_t n = ::read(event_fd, &count, sizeof(count));
      while (commands.pop(record)) publish(record);
      if (stopping.load()) break;
    }
  }

  // ---- Diagnostics ------------------------------------------------------------------------

  std::string describeSubscription(const char* what, dds_entity_t reader,
                                   const std::string& ros_topic, const std::string& type,
                                   Ros2Reliability reliability, const SubscriptionHealth& health,
                                   const std::string& expected_frame, const char* frame_option,
                                   const char* frame_hint, bool one_publisher) const {
    dds_subscription_matched_status_t matched{};
    dds_get_subscription_matched_status(reader, &matched);
    const bool too_many = one_publisher && matched.current_count > 1;
    if (health.accepted.load() > 0 && !too_many) return "";
    std::string out = std::string(what) + " on ROS topic '" + ros_topic + "' (DDS topic '" +
                      toDdsTopicName(ros_topic) + "', type '" + type + "', domain " +
                      std::to_string(domain) + "): ";
    if (too_many) {
      return out + std::to_string(matched.current_count) + " publishers on " + ros_topic +
             ": exactly one sensor must publish (" + std::to_string(multiple_publishers.load()) +
             " samples refused meanwhile); stop the others (ros2 topic info -v " + ros_topic +
             " lists them).";
    }
    if (matched.current_count == 0) {
      out +=
          "no publisher matched; check that the publisher runs, that it publishes this topic, "
          "ROS_DOMAIN_ID (this node: " +
          std::to_string(domain) + ") and CYCLONEDDS_URI (" + uri + ")";
      if (reliability == Ros2Reliability::kReliable) {
        out +=
            ", and that it is reliable (this reader is reliable: a best-effort publisher does "
            "not match; use best-effort)";
      }
      return out + ".";
    }
    out += std::to_string(matched.current_count) + " publisher(s) matched but no valid sample came";
    const std::uint64_t refused = health.refused.load();
    if (refused > 0) {
      out += " (" + std::to_string(refused) + " refused";
      std::lock_guard<std::mutex> lock(health.mutex);
      if (!health.last_wrong_frame.empty()) {
        out += "; frame_id " + quoteInput(health.last_wrong_frame) + " seen where '" +
               expected_frame + "' (" + frame_option + ") is expected: " + frame_hint;
      }
      out += ")";
    }
    return out + ".";
  }
};

namespace detail {
builtin_interfaces_msg_dds__Time_ realtimeStamp() noexcept {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  builtin_interfaces_msg_dds__Time_ stamp{};
  stamp.sec_ = static_cast<std::int32_t>(now.tv_sec);
  stamp.nanosec_ = static_cast<std::uint32_t>(now.tv_nsec);
  return stamp;
}
}  // namespace detail

Ros2HapticDevice::Ros2HapticDevice(const Ros2DeviceConfig& config,
                                   std::shared_ptr<const RobotModel> twin,
                                   const std::string& twin_urdf, const Eigen::Isometry3d& X_HR)
    : impl_(std::make_unique<Impl>()) {
  config.validate();
  if (!twin) throw std::invalid_argument("Ros2HapticDevice: no twin model");
  if (twin->getNumJoints() > DeviceCommand::kMaxJoints) {
    throw std::invalid_argument("Ros2HapticDevice: the twin has " +
                                std::to_string(twin->getNumJoints()) + " joints, at most " +
                                std::to_string(DeviceCommand::kMaxJoints) + " are published");
  }
  if (twin_urdf.empty()) {
    throw std::invalid_argument(
        "Ros2HapticDevice: the twin's URDF (its robot description) is empty");
  }
  Impl& d = *impl_;
  d.config = config;
  d.domain = resolveRos2DomainId(config.domain_id);
  d.name = "ros2:" + std::to_string(d.domain);
  d.uri = detail::cycloneUri();
  d.twin = std::move(twin);
  if (config.pose_source == FlangePoseSource::kJointState) {
    d.kinematics = std::make_unique<HapticRobotKinematics>(
        std::make_shared<const RobotModel>(loadHapticRobotModel(config.robot)));
    checkBaseFrame(config, d.kinematics->getModel());
  }
  d.viewer = std::make_unique<detail::TwinViewerMessages>(d.twin, twin_urdf, X_HR,
                                                          config.base_frame, config.tf_prefix);
  d.max_pose_age_ns = static_cast<std::int64_t>(config.max_pose_age_s * 1e9);
  d.reconnect_timeout_ns = static_cast<std::int64_t>(config.reconnect_timeout_s * 1e9);
  d.viewer_period_ns =
      config.viewer_rate_hz > 0.0 ? static_cast<std::int64_t>(1e9 / config.viewer_rate_hz) : 0;

  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(d.domain), nullptr, nullptr);
  if (participant <= 0) {
    throw std::runtime_error("cannot create a DDS participant in domain " +
                             std::to_string(d.domain) + " (" + dds_strretcode(participant) +
                             "): check CYCLONEDDS_URI (" + d.uri +
                             ": Cyclone DDS reads its configuration from it) and ROS_DOMAIN_ID");
  }
  d.participant = DdsEntity(participant);

  using detail::createReader;
  using detail::createWriter;
  const dds_entity_t wrench_topic = d.createTopic(geometry_msgs_msg_dds__WrenchStamped__desc,
                                                  "wrench_topic", config.wrench_topic);
  d.wrench_type = geometry_msgs_msg_dds__WrenchStamped__desc.m_typename;
  d.wrench_reader = createReader(participant, wrench_topic, {config.wrench_reliability, false, 1},
                                 "creating the reader of " + config.wrench_topic);
  const bool joints = config.pose_source == FlangePoseSource::kJointState;
  const dds_topic_descriptor_t& pose_descriptor =
      joints ? sensor_msgs_msg_dds__JointState__desc : geometry_msgs_msg_dds__PoseStamped__desc;
  const std::string& pose_topic_name = joints ? config.joint_state_topic : config.pose_topic;
  const dds_entity_t pose_topic =
      d.createTopic(pose_descriptor, joints ? "joint_state_topic" : "pose_topic", pose_topic_name);
  d.pose_type = pose_descriptor.m_typename;
  d.pose_reader = createReader(participant, pose_topic, {config.pose_reliability, false, 1},
                               "creating the reader of " + pose_topic_name);

  const detail::DdsQos reliable{Ros2Reliability::kReliable, false, 1};
  d.target_writer = createWriter(
      participant,
      d.createTopic(geometry_msgs_msg_dds__PoseStamped__desc, "target_topic", config.target_topic),
      reliable, "creating the writer of " + config.target_topic);
  d.joint_state_writer =
      createWriter(participant,
                   d.createTopic(sensor_msgs_msg_dds__JointState__desc, "twin_joint_state_topic",
                                 config.twin_joint_state_topic),
                   reliable, "creating the writer of " + config.twin_joint_state_topic);
  d.tf_writer = createWriter(
      participant, d.createTopic(tf2_msgs_msg_dds__TFMessage__desc, "tf_topic", config.tf_topic),
      reliable, "creating the writer of " + config.tf_topic);
  d.description_writer = createWriter(
      participant,
      d.createTopic(std_msgs_msg_dds__String__desc, "description_topic", config.description_topic),
      {Ros2Reliability::kReliable, true, 1}, "creating the writer of " + config.description_topic);
  std_msgs_msg_dds__String_ description{const_cast<char*>(twin_urdf.c_str())};
  const dds_return_t written = dds_write(d.description_writer, &description);
  if (written != DDS_RETCODE_OK) {
    throw std::runtime_error("publishing the robot description on " + config.description_topic +
                             ": " + dds_strretcode(written) + " (Cyclone DDS)");
  }

  d.waitset =
      DdsEntity(detail::checkDdsEntity(dds_create_waitset(participant), "dds_create_waitset"));
  d.stop_condition = DdsEntity(
      detail::checkDdsEntity(dds_create_guardcondition(participant), "dds_create_guardcondition"));
  for (const dds_entity_t reader : {d.wrench_reader, d.pose_reader}) {
    const dds_entity_t condition = detail::checkDdsEntity(
        dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
    detail::checkDds(dds_waitset_attach(d.waitset.get(), condition, condition),
                     "dds_waitset_attach");
  }
  detail::checkDds(dds_waitset_attach(d.waitset.get(), d.stop_condition.get(), 0),
                   "dds_waitset_attach");
  d.event_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (d.event_fd < 0) throw std::system_error(errno, std::generic_category(), "eventfd");
  d.receiver = startIoThread("ht-ros2-recv", [&d] { d.receiveLoop(); });
  d.publisher = startIoThread("ht-ros2-pub", [&d] { d.publishLoop(); });
}

Ros2HapticDevice::~Ros2HapticDevice() = default;

const char* Ros2HapticDevice::getName() const {
  return impl_->name.c_str();
}

int Ros2HapticDevice::getDomainId() const {
  return impl_->domain;
}

void Ros2HapticDevice::poll(std::int64_t now_ns, DeviceReading& reading) noexcept {
  Impl& d = *impl_;
  d.snapshots.read(d.latest);
  const Snapshot& s = d.latest;
  const bool new_wrench = s.wrench_count != d.polled_wrench_count;
  d.polled_wrench_count = s.wrench_count;
  reading.valid = s.has_wrench && s.has_pose;
  reading.fresh =
      reading.valid && new_wrench && s.wrench_posed && now_ns - s.pose_t_ns <= d.max_pose_age_ns;
  reading.flags = (reading.valid ? kDeviceReady : 0u) | (s.multiple_publishers ? kSensorFault : 0u);
  // A driver silent for the reconnect timeout ended its session, as a UDP link's does: the node
  // starts over (the reading stays valid so that it sees the session change, as over UDP).
  const bool silent = s.has_wrench && now_ns - s.wrench_t_ns > d.reconnect_timeout_ns;
  reading.session_id = silent ? 0u : s.session_id;
  // The reading is a sample (as over UDP): written only with a new one.
  if (!new_wrench) return;
  reading.t_ns = s.wrench_t_ns;
  reading.wrench_F_H = Eigen::Map<const Vector6d>(s.wrench_F_H.data());
  reading.X_HF.matrix() = Eigen::Map<const Eigen::Matrix4d>(s.X_HF.data());
  d.handed_stamp = s.wrench_stamp;
}

void Ros2HapticDevice::send(std::int64_t now_ns, const DeviceCommand& command) noexcept {
  Impl& d = *impl_;
  CommandRecord record;
  record.now_ns = now_ns;
  Eigen::Map<Eigen::Matrix4d>(record.X_HF_setpoint.data()) = command.X_HF_setpoint.matrix();
  record.state = command.state;
  record.num_joints = command.num_joints;
  record.q = command.q;
  record.qd = command.qd;
  record.stamp = d.handed_stamp;
  if (!d.commands.push(record)) {
    d.send_errors.fetch_add(1);
    return;
  }
  d.wake();
}

DeviceLinkStats Ros2HapticDevice::getLinkStats() const {
  const Impl& d = *impl_;
  DeviceLinkStats stats;
  stats.received = d.received.load();
  stats.rejected = d.rejected.load();
  stats.poses_received = d.poses_received.load();
  stats.wrong_frame = d.wrong_frame.load();
  stats.missing_joints = d.missing_joints.load();
  stats.non_finite = d.non_finite.load();
  stats.multiple_publishers = d.multiple_publishers.load();
  stats.viewer_published = d.viewer_published.load();
  stats.sent = d.sent.load();
  stats.send_errors = d.send_errors.load();
  return stats;
}

std::string Ros2HapticDevice::describeConnectFailure() const {
  const Impl& d = *impl_;
  const bool joints = d.config.pose_source == FlangePoseSource::kJointState;
  // Option names written here: the node rewrites field names only in validate()'s messages.
  std::string out = d.describeSubscription(
      "the wrench", d.wrench_reader, d.config.wrench_topic, d.wrench_type,
      d.config.wrench_reliability, d.wrench_health, d.config.sensor_frame, "--ros2-sensor-frame",
      "the frame must be the flange F (the wrench at F); only if the publisher's frame is F "
      "under another name, set --ros2-sensor-frame to it, else fix the publisher",
      true);
  std::string pose = d.describeSubscription(
      joints ? "the joint states" : "the flange pose", d.pose_reader,
      joints ? d.config.joint_state_topic : d.config.pose_topic, d.pose_type,
      d.config.pose_reliability, d.pose_health, joints ? "" : d.config.base_frame,
      "--ros2-base-frame",
      "the pose must be in the haptic robot's base frame H; only if the publisher's frame is H "
      "under another name, set --ros2-base-frame to it, else fix the publisher",
      false);
  if (joints && !pose.empty() && d.missing_joints.load() > 0) {
    std::lock_guard<std::mutex> lock(d.missing_mutex);
    pose += " JointStates lacked joint '" + d.last_missing_joint +
            "' of the haptic robot's model " + quoteInput(d.config.robot.model) +
            ": check --haptic-robot (and --haptic-robot-base-link, --haptic-robot-flange-link) and "
            "the driver's joint names.";
  }
  if (!out.empty() && !pose.empty()) out += "\n";
  return out + pose;
}

}  // namespace haptictwin
