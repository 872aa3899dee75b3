// Delivers a robot program over ROS 2: one trajectory_msgs/msg/JointTrajectory, published once,
// reliable, on the topic ros2_controllers' joint trajectory controller executes
// (/joint_trajectory_controller/joint_trajectory: it subscribes reliable and volatile), after a
// subscriber has been discovered, and held until every matched subscriber acknowledged it.
// Through Cyclone DDS with ROS 2's wire conventions (ros2_names.hpp, ros2_domain.hpp), as the
// ROS 2 device speaks. Not real-time code: it runs once, at the end of haptictwin-program.
#pragma once

#include <cstdint>
#include <string>

#include "haptictwin/program/joint_program.hpp"

namespace haptictwin {

/// The default topic: ros2_controllers' JointTrajectoryController named
/// joint_trajectory_controller.
inline constexpr const char* kDefaultJointTrajectoryTopic =
    "/joint_trajectory_controller/joint_trajectory";

/// The longest wait publishJointTrajectory accepts for a subscriber or an acknowledgement (s):
/// an hour keeps its conversion to DDS's int64 ns far in range (3.6e12 ns). haptictwin-program's
/// --ros2-match-timeout and --ros2-ack-timeout are bounded by it.
inline constexpr double kMaxRos2Timeout_s = 3600.0;

struct JointTrajectoryPublishConfig {
  std::string topic = kDefaultJointTrajectoryTopic;  ///< ROS 2 name (checkRos2TopicName)
  int domain_id = -1;                ///< 0..232; -1: ROS_DOMAIN_ID (resolveRos2DomainId)
  double match_timeout_s = 10.0;     ///< s: wait for a subscriber, (0, kMaxRos2Timeout_s]
  double ack_timeout_s = 10.0;       ///< s: wait for its acknowledgement, (0, kMaxRos2Timeout_s]
  std::int64_t start_offset_ns = 0;  ///< time_from_start of the first point (timeFromStart_ns)
};

/// What happened on the wire.
struct JointTrajectoryPublishResult {
  std::string dds_topic;  ///< "rt/joint_trajectory_controller/joint_trajectory"
  std::string dds_type;   ///< from the generated descriptor
  int domain_id = 0;
  int subscribers = 0;        ///< matched when the sample was written
  bool acknowledged = false;  ///< every matched reader acknowledged it within ack_timeout_s
  /// Every reader matched when the sample was written is reliable. A best-effort reader's
  /// "acknowledged" proves nothing (it acknowledges nothing and may have dropped the sample).
  bool reader_reliable = false;
};

/// Publishes `program` once: joint names, position-only points, time_from_start
/// (timeFromStart_ns), header.stamp 0 and frame_id "". Throws std::runtime_error naming the
/// topic (ROS and DDS names), type, domain and CYCLONEDDS_URI when no subscriber appears within
/// match_timeout_s ("is the controller active? ros2 control list_controllers"), or when the
/// acknowledgement does not come within ack_timeout_s; std::invalid_argument for a bad topic name,
/// timeout or domain (resolveRos2DomainId's message). Waits block the calling thread, bounded
/// by the two timeouts.
JointTrajectoryPublishResult publishJointTrajectory(const JointProgram& program,
                                                    const JointTrajectoryPublishConfig& config);

}  // namespace haptictwin
