#include "peer_dds.hpp"

#include <memory>
#include <stdexcept>

#include "geometry_msgs/msg/dds_/PoseStamped_.h"
#include "geometry_msgs/msg/dds_/WrenchStamped_.h"
#include "sensor_msgs/msg/dds_/JointState_.h"
#include "std_msgs/msg/dds_/String_.h"
#include "tf2_msgs/msg/dds_/TFMessage_.h"

namespace haptictwin::peer {

namespace {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

// ROS 2's profiles as rmw_cyclonedds maps them: keep-last history, the depth of the profile.
Qos makeQos(bool reliable, int depth, bool transient_local = false) {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.get(),
                      transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  return q;
}

dds_entity_t makeTopic(dds_entity_t pp, const dds_topic_descriptor_t* desc,
                       const std::string& ros_name) {
  const std::string name = wireTopic(ros_name);
  const dds_entity_t t = dds_create_topic(pp, desc, name.c_str(), nullptr, nullptr);
  if (t < 0) {
    throw std::runtime_error("dds_create_topic '" + name + "': " + dds_strretcode(t));
  }
  return t;
}

}  // namespace

PeerDds::PeerDds(const PeerOptions& o) : domain(rosDomainId()) {
  participant =
      checkDds(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr),
               "dds_create_participant (check CYCLONEDDS_URI)");
  try {
    const bool wrench_reliable = o.wrench_reliability == "reliable";
    wrench_writer = checkDds(
        dds_create_writer(
            participant,
            makeTopic(participant, &geometry_msgs_msg_dds__WrenchStamped__desc, o.wrench_topic),
            makeQos(wrench_reliable, wrench_reliable ? 10 : 5).get(), nullptr),
        "dds_create_writer (wrench)");
    const bool joints = o.pose_source == "joint-states";
    pose_writer = checkDds(
        dds_create_writer(participant,
                          joints ? makeTopic(participant, &sensor_msgs_msg_dds__JointState__desc,
                                             o.joint_state_topic)
                                 : makeTopic(participant, &geometry_msgs_msg_dds__PoseStamped__desc,
                                             o.pose_topic),
                          makeQos(false, 5).get(), nullptr),
        "dds_create_writer (pose)");
    const Qos reliable = makeQos(true, 10);
    target_reader = checkDds(
        dds_create_reader(
            participant,
            makeTopic(participant, &geometry_msgs_msg_dds__PoseStamped__desc, o.target_topic),
            reliable.get(), nullptr),
        "dds_create_reader (target)");
    twin_joint_state_reader =
        checkDds(dds_create_reader(participant,
                                   makeTopic(participant, &sensor_msgs_msg_dds__JointState__desc,
                                             o.twin_joint_state_topic),
                                   reliable.get(), nullptr),
                 "dds_create_reader (twin joint states)");
    tf_reader = checkDds(
        dds_create_reader(participant,
                          makeTopic(participant, &tf2_msgs_msg_dds__TFMessage__desc, o.tf_topic),
                          reliable.get(), nullptr),
        "dds_create_reader (tf)");
    description_reader =
        checkDds(dds_create_reader(
                     participant,
                     makeTopic(participant, &std_msgs_msg_dds__String__desc, o.description_topic),
                     makeQos(true, 1, true).get(), nullptr),
                 "dds_create_reader (robot description)");
    waitset = checkDds(dds_create_waitset(participant), "dds_create_waitset");
    for (const dds_entity_t r :
         {target_reader, twin_joint_state_reader, tf_reader, description_reader}) {
      const dds_entity_t c =
          checkDds(dds_create_readcondition(r, DDS_ANY_STATE), "dds_create_readcondition");
      checkDds(dds_waitset_attach(waitset, c, r), "dds_waitset_attach");
    }
  } catch (...) {
    dds_delete(participant);
    throw;
  }
}

PeerDds::~PeerDds() {
  dds_delete(participant);
}

}  // namespace haptictwin::peer
