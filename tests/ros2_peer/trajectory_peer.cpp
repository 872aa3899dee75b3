// ros2_trajectory_peer: plays joint_trajectory_controller's subscription for the tests of
// publishJointTrajectory (docs/ros2.md "Delivering a program"). With plain Cyclone DDS and ROS 2's
// wire conventions (peer_wire.hpp; none of the publisher's code, so it cannot share its mistakes)
// it subscribes reliable, volatile, keep-last 1 (rclcpp::SystemDefaultsQoS, as the controller
// does) to one JointTrajectory topic, prints "ready" once its reader exists, waits at most
// --timeout s for one sample and writes it as JSON to --output: exit 0; 1 on timeout; 2 on a bad
// command line or a DDS error.
//   ros2_trajectory_peer --topic /joint_trajectory_controller/joint_trajectory --output got.json
//                        [--timeout 10]
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "peer_wire.hpp"
#include "trajectory_msgs/msg/dds_/JointTrajectory_.h"

using namespace haptictwin::peer;

namespace {

constexpr double kMaxTimeout_s = 600.0;  // a test's wait, bounded so the ns conversion is exact

struct Options {
  std::string topic, output;
  double timeout_s = 10.0;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string name = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(name + " needs a value");
    const std::string value = argv[++i];
    if (name == "--topic") {
      o.topic = value;
    } else if (name == "--output") {
      o.output = value;
    } else if (name == "--timeout") {
      char* end = nullptr;
      o.timeout_s = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !(o.timeout_s > 0.0 && o.timeout_s <= kMaxTimeout_s)) {
        throw std::invalid_argument("--timeout '" + value + "': give seconds in (0, 600]");
      }
    } else {
      throw std::invalid_argument("unknown option '" + name +
                                  "' (--topic NAME --output FILE [--timeout S])");
    }
  }
  if (o.topic.empty() || o.topic[0] != '/' || o.output.empty()) {
    throw std::invalid_argument("give --topic /ros/name and --output FILE");
  }
  return o;
}

nlohmann::json doubles(const dds_sequence_double& seq) {
  nlohmann::json out = nlohmann::json::array();
  for (std::uint32_t i = 0; i < seq._length; ++i) out.push_back(seq._buffer[i]);
  return out;
}

nlohmann::json toJson(const trajectory_msgs_msg_dds__JointTrajectory_& m) {
  nlohmann::json j;
  j["header"] = {
      {"stamp", {{"sec", m.header_.stamp_.sec_}, {"nanosec", m.header_.stamp_.nanosec_}}},
      {"frame_id", m.header_.frame_id_ ? m.header_.frame_id_ : ""}};
  j["joint_names"] = nlohmann::json::array();
  for (std::uint32_t i = 0; i < m.joint_names_._length; ++i) {
    j["joint_names"].push_back(m.joint_names_._buffer[i]);
  }
  j["points"] = nlohmann::json::array();
  for (std::uint32_t k = 0; k < m.points_._length; ++k) {
    const trajectory_msgs_msg_dds__JointTrajectoryPoint_& p = m.points_._buffer[k];
    j["points"].push_back(
        {{"positions", doubles(p.positions_)},
         {"velocities", doubles(p.velocities_)},
         {"accelerations", doubles(p.accelerations_)},
         {"effort", doubles(p.effort_)},
         {"time_from_start",
          {{"sec", p.time_from_start_.sec_}, {"nanosec", p.time_from_start_.nanosec_}}}});
  }
  return j;
}

// Waits until `deadline` for one valid sample on `reader` and writes it; false on timeout.
bool receiveOne(dds_entity_t participant, dds_entity_t reader, dds_time_t deadline,
                const std::string& output) {
  const dds_entity_t waitset = checkDds(dds_create_waitset(participant), "dds_create_waitset");
  const dds_entity_t condition =
      checkDds(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
  checkDds(dds_waitset_attach(waitset, condition, reader), "dds_waitset_attach");
  while (dds_time() < deadline) {
    checkDds(dds_waitset_wait_until(waitset, nullptr, 0, deadline), "dds_waitset_wait_until");
    void* samples[1] = {nullptr};
    dds_sample_info_t info{};
    const dds_return_t n = checkDds(dds_take(reader, samples, &info, 1, 1), "dds_take");
    if (n == 0) continue;
    const bool valid = info.valid_data;
    nlohmann::json j;
    if (valid)
      j = toJson(*static_cast<const trajectory_msgs_msg_dds__JointTrajectory_*>(samples[0]));
    dds_return_loan(reader, samples, n);
    if (!valid) continue;
    std::ofstream out(output);
    out << j.dump(2) << "\n";
    out.close();
    if (!out) throw std::runtime_error("cannot write --output " + output);
    return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  dds_entity_t participant = 0;
  try {
    const Options o = parse(argc, argv);
    participant = checkDds(
        dds_create_participant(static_cast<dds_domainid_t>(rosDomainId()), nullptr, nullptr),
        "dds_create_participant (check CYCLONEDDS_URI)");
    const std::string wire = wireTopic(o.topic);
    const dds_entity_t topic =
        checkDds(dds_create_topic(participant, &trajectory_msgs_msg_dds__JointTrajectory__desc,
                                  wire.c_str(), nullptr, nullptr),
                 "dds_create_topic");
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
    dds_delete_qos(qos);
    checkDds(reader, "dds_create_reader");
    std::cout << "ready" << std::endl;
    const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(o.timeout_s * 1e9);
    const bool got = receiveOne(participant, reader, deadline, o.output);
    dds_delete(participant);
    if (!got) {
      std::cerr << "ros2_trajectory_peer: no JointTrajectory on " << wire << " within "
                << o.timeout_s << " s\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    if (participant > 0) dds_delete(participant);
    std::cerr << "ros2_trajectory_peer: " << e.what() << "\n";
    return 2;
  }
}
