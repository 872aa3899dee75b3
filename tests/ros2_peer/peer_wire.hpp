// The peers' ROS 2 wire conventions with plain Cyclone DDS (no code of the device's): the DDS
// topic of a ROS name, ROS_DOMAIN_ID, the clock of header stamps, and DDS return codes.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace haptictwin::peer {

/// CLOCK_REALTIME now (ns): the clock of ROS 2 header stamps.
std::int64_t realtimeNow_ns();

/// The DDS topic of a ROS name ("/a/b" -> "rt/a/b").
std::string wireTopic(const std::string& ros_name);

/// ROS_DOMAIN_ID from the environment (0 when unset, as ROS 2 does); throws
/// std::invalid_argument naming the variable for a value outside 0..232.
int rosDomainId();

/// Throws std::runtime_error "<what>: <Cyclone's text>" when rc < 0; returns rc.
dds_return_t checkDds(dds_return_t rc, const char* what);

}  // namespace haptictwin::peer
