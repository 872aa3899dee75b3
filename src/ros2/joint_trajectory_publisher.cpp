// publishJointTrajectory: one JointTrajectory written with Cyclone DDS's C API, in memory owned
// here (std::vector storage the sample's sequences point into; nothing is allocated by Cyclone on
// the write path, nothing to free by hand).
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds_entity.hpp"
#include "dds_sequence.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/program/joint_trajectory_yaml.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "haptictwin/ros2/ros2_names.hpp"
#include "trajectory_msgs/msg/dds_/JointTrajectory_.h"

namespace haptictwin {
namespace {

using detail::DdsEntity;

// At most 1e6 points: 17 min of a 1 kHz recording kept whole (tolerance 0 on a motion that bends
// at every row), or a 2 h one (7.2e6 rows) reduced to one row in seven; a larger program is
// refused (a larger waypoint tolerance reduces it). At most 64 joints (a URDF chain; the device
// publishes 16). The serialized message (XCDR1) is then at most 1e6 * (4 * 4 sequence lengths + 4
// padding + 8 * 64 positions + 8 time) + 64 names (< 1 MB) ~= 540 MB, below Cyclone's default
// Internal/MaxSampleSize (2147483647 B) and its 32-bit sequence lengths; a 7-joint arm's 1e6 points
// are about 85 MB.
constexpr std::size_t kMaxPoints = 1'000'000;
constexpr std::size_t kMaxJoints = 64;
constexpr std::size_t kMaxJointNameLength = 256;
constexpr std::uint64_t kMaxSerializedBytes =
    kMaxPoints * (4 * 4 + 4 + 8 * kMaxJoints + 8) + kMaxJoints * (4 + kMaxJointNameLength + 1);
static_assert(kMaxSerializedBytes < 2147483647ull, "Cyclone's default MaxSampleSize");

// A volatile reader that has not yet discovered this writer drops what it is sent and, at the
// writer's first heartbeat, takes everything up to it as history it never gets (Cyclone starts a
// volatile reader there): the writer sees only its own side of discovery, so it waits this long
// after the match (SEDP reaches the reader within one network round trip, ms) before writing.
constexpr dds_duration_t kReaderDiscoverySettle = DDS_MSECS(250);

std::string describeTopic(const std::string& ros_topic, int domain) {
  return "ROS topic '" + ros_topic + "' (DDS topic '" + toDdsTopicName(ros_topic) + "', type '" +
         trajectory_msgs_msg_dds__JointTrajectory__desc.m_typename + "', domain " +
         std::to_string(domain) + ", CYCLONEDDS_URI " + detail::cycloneUri() + ")";
}

dds_duration_t checkTimeout(const char* field, double timeout_s) {
  if (!(timeout_s > 0.0 && timeout_s <= kMaxRos2Timeout_s)) {
    throw std::invalid_argument("publishJointTrajectory: " + std::string(field) + " " +
                                shortestText(timeout_s) + " s is not a wait: give one in (0, " +
                                shortestText(kMaxRos2Timeout_s) + "] s");
  }
  return static_cast<dds_duration_t>(std::llround(timeout_s * 1e9));
}

void checkProgram(const JointProgram& program, std::int64_t start_offset_ns) {
  const std::string what = "publishJointTrajectory: ";
  const std::size_t joints = program.numJoints(), points = program.numPoints();
  if (joints == 0 || points == 0) {
    throw std::invalid_argument(what + "the program has " + std::to_string(joints) +
                                " joints and " + std::to_string(points) +
                                " points: the controller refuses an empty trajectory");
  }
  if (joints > kMaxJoints || points > kMaxPoints) {
    throw std::invalid_argument(what + "the program has " + std::to_string(points) + " points of " +
                                std::to_string(joints) + " joints: at most " +
                                std::to_string(kMaxPoints) + " points of " +
                                std::to_string(kMaxJoints) +
                                " joints are sent (reduce it with a larger waypoint tolerance)");
  }
  if (program.q.size() != points * joints) {
    throw std::invalid_argument(what + "the program holds " + std::to_string(program.q.size()) +
                                " positions for " + std::to_string(points) + " points of " +
                                std::to_string(joints) + " joints");
  }
  for (const std::string& name : program.joint_names) {
    if (name.empty() || name.size() > kMaxJointNameLength) {
      throw std::invalid_argument(what + "joint name '" + name + "' is empty or longer than " +
                                  std::to_string(kMaxJointNameLength) + " characters");
    }
  }
  for (std::size_t k = 0; k < points; ++k) {
    const std::int64_t t = program.time_ns[k];
    try {
      timeFromStartDuration(program, k, start_offset_ns);  // the YAML's bounds and messages
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(what + e.what());
    }
    if (k > 0 && t <= program.time_ns[k - 1]) {
      throw std::invalid_argument(what + "point " + std::to_string(k) + " at " + std::to_string(t) +
                                  " ns is not after point " + std::to_string(k - 1) + " at " +
                                  std::to_string(program.time_ns[k - 1]) +
                                  " ns: the controller refuses times that do not increase");
    }
    for (std::size_t j = 0; j < joints; ++j) {
      if (!std::isfinite(program.at(k, j))) {
        throw std::invalid_argument(what + "point " + std::to_string(k) + ", joint '" +
                                    program.joint_names[j] + "' has position " +
                                    shortestText(program.at(k, j)));
      }
    }
  }
}

// The sample and the storage its sequences point into.
struct TrajectorySample {
  std::vector<std::string> names;
  std::vector<char*> name_pointers;
  std::vector<double> positions;  // a copy of program.q: the sequences need non-const buffers
  std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_> points;
  trajectory_msgs_msg_dds__JointTrajectory_ message{};

  TrajectorySample(const JointProgram& program, std::int64_t start_offset_ns)
      : names(program.joint_names), positions(program.q), points(program.numPoints()) {
    for (std::string& name : names) name_pointers.push_back(name.data());
    const std::size_t n = program.numJoints();
    for (std::size_t k = 0; k < points.size(); ++k) {
      trajectory_msgs_msg_dds__JointTrajectoryPoint_& p = points[k];
      p.positions_._maximum = p.positions_._length = static_cast<std::uint32_t>(n);
      p.positions_._buffer = positions.data() + k * n;
      p.positions_._release = false;  // velocities, accelerations, effort: {} is empty
      const RosDuration t = timeFromStartDuration(program, k, start_offset_ns);  // checkProgram
      p.time_from_start_.sec_ = t.sec;
      p.time_from_start_.nanosec_ = t.nanosec;
    }
    message.header_.frame_id_ = const_cast<char*>("");  // stamp {0, 0}: start on arrival
    detail::pointSequence(message.joint_names_, name_pointers);
    detail::pointSequence(message.points_, points);
  }
  TrajectorySample(const TrajectorySample&) = delete;
  TrajectorySample& operator=(const TrajectorySample&) = delete;
};

// Waits until at least one reader matched `writer` or `deadline` passed; the matched count.
int waitForSubscriber(dds_entity_t participant, dds_entity_t writer, dds_time_t deadline) {
  detail::checkDds(dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS),
                   "dds_set_status_mask (publication matched)");
  const DdsEntity waitset(
      detail::checkDdsEntity(dds_create_waitset(participant), "dds_create_waitset"));
  detail::checkDds(dds_waitset_attach(waitset.get(), writer, writer), "dds_waitset_attach");
  for (;;) {
    dds_publication_matched_status_t matched{};
    detail::checkDds(dds_get_publication_matched_status(writer, &matched),
                     "dds_get_publication_matched_status");
    if (matched.current_count > 0) return static_cast<int>(matched.current_count);
    if (dds_time() >= deadline) return 0;
    const dds_return_t rc = dds_waitset_wait_until(waitset.get(), nullptr, 0, deadline);
    if (rc < 0) detail::checkDds(rc, "dds_waitset_wait_until");
  }
}

// Whether every reader matched by `writer` asked for reliable delivery (false when none is
// matched): only a reliable reader's acknowledgement says it holds the sample.
bool matchedReadersReliable(dds_entity_t writer) {
  std::vector<dds_instance_handle_t> handles(8);
  dds_return_t n = 0;
  for (;;) {  // the set may grow between the two calls
    n = dds_get_matched_subscriptions(writer, handles.data(), handles.size());
    if (n < 0) detail::checkDds(n, "dds_get_matched_subscriptions");
    if (static_cast<std::size_t>(n) <= handles.size()) break;
    handles.resize(static_cast<std::size_t>(n));
  }
  int seen = 0;
  for (dds_return_t i = 0; i < n; ++i) {
    dds_builtintopic_endpoint_t* reader = dds_get_matched_subscription_data(writer, handles[i]);
    if (reader == nullptr) continue;  // unmatched since: not a reader of the program
    dds_reliability_kind_t kind = DDS_RELIABILITY_BEST_EFFORT;  // a reader's default
    dds_duration_t max_blocking = 0;
    if (reader->qos != nullptr) dds_qget_reliability(reader->qos, &kind, &max_blocking);
    dds_builtintopic_free_endpoint(reader);
    if (kind != DDS_RELIABILITY_RELIABLE) return false;
    ++seen;
  }
  return seen > 0;
}

}  // namespace

using detail::checkDds;

JointTrajectoryPublishResult publishJointTrajectory(const JointProgram& program,
                                                    const JointTrajectoryPublishConfig& config) {
  checkRos2TopicName("topic", config.topic);
  const int domain_id = resolveRos2DomainId(config.domain_id);  // refuses one outside 0..232
  const dds_duration_t match_timeout = checkTimeout("match_timeout_s", config.match_timeout_s);
  const dds_duration_t ack_timeout = checkTimeout("ack_timeout_s", config.ack_timeout_s);
  checkProgram(program, config.start_offset_ns);
  const TrajectorySample sample(program, config.start_offset_ns);

  JointTrajectoryPublishResult result;
  result.domain_id = domain_id;
  result.dds_topic = toDdsTopicName(config.topic);
  result.dds_type = trajectory_msgs_msg_dds__JointTrajectory__desc.m_typename;
  const std::string where = describeTopic(config.topic, result.domain_id);

  const DdsEntity participant(detail::checkDdsEntity(
      dds_create_participant(static_cast<dds_domainid_t>(result.domain_id), nullptr, nullptr),
      "creating a DDS participant for " + where + " (check CYCLONEDDS_URI)"));
  const dds_entity_t topic = detail::checkDdsEntity(
      dds_create_topic(participant.get(), &trajectory_msgs_msg_dds__JointTrajectory__desc,
                       result.dds_topic.c_str(), nullptr, nullptr),
      "creating the DDS topic of " + where);
  // Reliable, keep-last 1, volatile: what JointTrajectoryController's subscription asks for
  // (rclcpp::SystemDefaultsQoS: reliable, volatile). A transient-local writer would match it
  // too (offered >= requested) but would hand this program to any transient-local reader that
  // joins later, which would then execute a stale motion: the program is for whoever listens now.
  const dds_entity_t writer =
      detail::createWriter(participant.get(), topic, {Ros2Reliability::kReliable, false, 1},
                           "creating the writer of " + where);

  result.subscribers = waitForSubscriber(participant.get(), writer, dds_time() + match_timeout);
  if (result.subscribers == 0) {
    throw std::runtime_error(
        "no subscriber of " + where + " matched within " + shortestText(config.match_timeout_s) +
        " s: is joint_trajectory_controller active? `ros2 control list_controllers`; is "
        "ROS_DOMAIN_ID the robot's? is the topic the controller's (`ros2 topic list`) and does "
        "CYCLONEDDS_URI let this machine reach the robot's?");
  }
  dds_sleepfor(kReaderDiscoverySettle);
  checkDds(dds_write(writer, &sample.message), "writing the program on " + where);
  dds_publication_matched_status_t matched{};
  checkDds(dds_get_publication_matched_status(writer, &matched),
           "dds_get_publication_matched_status");
  result.subscribers = static_cast<int>(matched.current_count);  // when the sample was written
  result.reader_reliable = matchedReadersReliable(writer);
  const dds_return_t acked = dds_wait_for_acks(writer, ack_timeout);
  if (acked == DDS_RETCODE_TIMEOUT) {
    throw std::runtime_error(std::to_string(result.subscribers) + " subscriber(s) of " + where +
                             " matched but did not acknowledge the program within " +
                             shortestText(config.ack_timeout_s) +
                             " s: is the robot's network reachable both ways (a firewall, "
                             "CYCLONEDDS_URI's interfaces)? raise the acknowledgement timeout "
                             "for a large program");
  }
  checkDds(acked, "waiting for the acknowledgement of the program on " + where);
  result.acknowledged = true;
  return result;
}

}  // namespace haptictwin
