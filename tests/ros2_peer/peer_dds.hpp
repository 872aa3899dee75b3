// The peer's DDS entities through Cyclone DDS's C API with ROS 2's wire conventions: topic
// "rt" + ROS name, the types of ros2/idl (haptictwin_ros2_msgs), ROS_DOMAIN_ID as the domain.
// Deliberately independent of the ROS 2 device's code: the peer checks the device, so it must not
// share its mistakes.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <string>

#include "peer_options.hpp"
#include "peer_wire.hpp"

namespace haptictwin::peer {

/// The participant, the topics and the readers and writers of the peer. The readers' read
/// conditions are attached to one waitset (the receiver thread waits on it).
struct PeerDds {
  explicit PeerDds(const PeerOptions& o);
  ~PeerDds();
  PeerDds(const PeerDds&) = delete;
  PeerDds& operator=(const PeerDds&) = delete;

  int domain = 0;
  dds_entity_t participant = 0;
  dds_entity_t wrench_writer = 0;  ///< WrenchStamped, reliability as --wrench-reliability
  dds_entity_t pose_writer = 0;    ///< JointState or PoseStamped (--pose-source), best effort
  dds_entity_t target_reader = 0;  ///< PoseStamped, reliable
  dds_entity_t twin_joint_state_reader = 0, tf_reader = 0;  ///< reliable, as RViz2 takes them
  dds_entity_t description_reader = 0;                      ///< reliable, transient-local
  dds_entity_t waitset = 0;
};

}  // namespace haptictwin::peer
