// ROS 2 names on the DDS wire (rmw_cyclonedds_cpp's conventions, ros2/README.md): a ROS topic
// "/a/b" is the DDS topic "rt/a/b". The DDS type names come from idlc's descriptors, never
// retyped here.
#pragma once

#include <string>

namespace haptictwin {

/// Prefix of every ROS 2 topic on the wire.
inline constexpr const char* kRos2TopicPrefix = "rt";

/// Throws std::invalid_argument naming `field` and the bad text unless `name` is a fully
/// qualified ROS 2 topic name: starts with '/', tokens of [A-Za-z0-9_] not starting with a
/// digit, separated by single '/', no trailing '/'.
void checkRos2TopicName(const std::string& field, const std::string& name);

/// "/a/b" -> "rt/a/b" (a checked name: checkRos2TopicName).
std::string toDdsTopicName(const std::string& ros_topic);

}  // namespace haptictwin
