#include "peer_options.hpp"

#include <cmath>
#include <stdexcept>

#include "app_options.hpp"
#include "command_line.hpp"
#include "option_tables.hpp"
#include "option_tables_node.hpp"

namespace haptictwin::peer {

namespace po = boost::program_options;
using app::OptionTable;
using P = PeerOptions;

namespace {

OptionTable<P> rosTable() {
  return {
      app::textEntry<P>("wrench-topic", HT_MEMBER(P, wrench_topic),
                        "geometry_msgs/WrenchStamped published (ROS name)"),
      app::enumEntry<P>("wrench-reliability", HT_MEMBER(P, wrench_reliability),
                        "the wrench writer's DDS reliability", {"best-effort", "reliable"}),
      app::textEntry<P>("sensor-frame", HT_MEMBER(P, sensor_frame), "the wrench's frame_id"),
      app::enumEntry<P>("pose-source", HT_MEMBER(P, pose_source),
                        "the robot's state published: the UR16e's JointState or the flange's "
                        "PoseStamped",
                        {"joint-states", "pose"}),
      app::textEntry<P>("joint-state-topic", HT_MEMBER(P, joint_state_topic),
                        "sensor_msgs/JointState of the UR16e (pose-source joint-states)"),
      app::textEntry<P>("pose-topic", HT_MEMBER(P, pose_topic),
                        "geometry_msgs/PoseStamped of the flange in base-frame (pose-source pose)"),
      app::textEntry<P>("base-frame", HT_MEMBER(P, base_frame),
                        "H: the pose's frame_id and the one expected on targets and /tf"),
      app::textEntry<P>("target-topic", HT_MEMBER(P, target_topic),
                        "geometry_msgs/PoseStamped flange targets taken (reliable)"),
      app::textEntry<P>("twin-joint-state-topic", HT_MEMBER(P, twin_joint_state_topic),
                        "the twin's sensor_msgs/JointState checked"),
      app::textEntry<P>("tf-topic", HT_MEMBER(P, tf_topic),
                        "the twin's tf2_msgs/TFMessage checked"),
      app::textEntry<P>("description-topic", HT_MEMBER(P, description_topic),
                        "the twin's URDF, std_msgs/String (reliable, transient-local), checked"),
      app::textEntry<P>("tf-prefix", HT_MEMBER(P, tf_prefix), "prefix of the twin's TF frames"),
      app::textEntry<P>("twin-model", HT_MEMBER(P, twin_model),
                        "the node's built-in twin model (its joints and links are checked)"),
      app::textEntry<P>("X_HR", HT_MEMBER(P, X_HR),
                        "the node's X_HR: x,y,z (m),roll,pitch,yaw (rad)", app::checkPoseText),
      app::boolEntry<P>("expect-twin", HT_MEMBER(P, expect_twin),
                        "a twin check (JointState, /tf, description) never exercised fails"),
  };
}

OptionTable<P> runTable() {
  return {
      app::numberEntry<P>("rate", HT_MEMBER(P, rate_hz), "Hz", "robot steps per second"),
      app::numberEntry<P>("publish-rate", HT_MEMBER(P, publish_rate_hz), "Hz",
                          "wrench and pose samples per second (divides --rate)"),
      app::textEntry<P>("start-pose", HT_MEMBER(P, start_pose),
                        "the flange's pose in H at start: x,y,z (m),roll,pitch,yaw (rad)",
                        app::checkPoseText),
      app::numberEntry<P>("setpoint-timeout", HT_MEMBER(P, setpoint_timeout_s), "s",
                          "no target for this long: the robot holds still"),
      app::numberEntry<P>("grip-after-still", HT_MEMBER(P, grip_after_still_s), "s",
                          "the hand grips once the target has not moved for this long"),
      app::numberEntry<P>(
          "silent-at", HT_MEMBER(P, silent_at_s), "s",
          "after the grip, by the wall clock: no wrench published from then (< 0: never)"),
      app::numberEntry<P>("silent-for", HT_MEMBER(P, silent_for_s), "s", "the silence's length"),
      app::numberEntry<P>(
          "wrong-frame-at", HT_MEMBER(P, wrong_frame_at_s), "s",
          "after the grip, by the wall clock: wrench samples with a wrong frame_id (< 0: never)"),
      app::countEntry<P, unsigned>("wrong-frame-count", HT_MEMBER(P, wrong_frame_count),
                                   app::kDimensionless, "how many wrong-frame samples", 0, 1000000),
      app::textEntry<P>("wrong-frame-id", HT_MEMBER(P, wrong_frame_id), "their frame_id"),
      app::numberEntry<P>("wrong-frame-force", HT_MEMBER(P, wrong_frame_force_N), "N",
                          "added along the flange's z to them, so that one taken would show"),
      app::numberEntry<P>("duration", HT_MEMBER(P, duration_s), "s", "stop after this long"),
      app::numberEntry<P>("exit-after-silence", HT_MEMBER(P, exit_after_silence_s), "s",
                          "once targets came, none for this long ends the run (0: never)"),
      app::pathOrNameEntry<P>("report", HT_MEMBER(P, report), "the JSON report written at exit"),
  };
}

void checkPeerOptions(const P& o) {
  o.robot.validate();
  o.hand.validate();
  if (!(o.rate_hz > 0.0) || !(o.publish_rate_hz > 0.0) || o.publish_rate_hz > o.rate_hz ||
      std::fabs(o.rate_hz / o.publish_rate_hz - std::round(o.rate_hz / o.publish_rate_hz)) > 1e-9) {
    throw std::invalid_argument("--publish-rate " + std::to_string(o.publish_rate_hz) +
                                " Hz must divide --rate " + std::to_string(o.rate_hz) + " Hz");
  }
  if (!(o.duration_s > 0.0)) throw std::invalid_argument("--duration must be > 0 s");
  for (const std::string* topic :
       {&o.wrench_topic, &o.joint_state_topic, &o.pose_topic, &o.target_topic,
        &o.twin_joint_state_topic, &o.tf_topic, &o.description_topic}) {
    if (topic->empty() || (*topic)[0] != '/') {
      throw std::invalid_argument("topic '" + *topic + "': a ROS name starts with '/'");
    }
  }
}

}  // namespace

bool parsePeerOptions(int argc, const char* const* argv, PeerOptions& o, std::ostream& out) {
  po::options_description all(
      "haptictwin-ros2-peer: the ROS 2 side of a UR16e set-up for the tests (docs/ros2.md)");
  all.add_options()("help,h", "print this help");
  static const OptionTable<P> ros = rosTable(), run = runTable();
  static const OptionTable<P> reports = {app::sensorReportsEntry<P>(HT_MEMBER(P, sensor_reports))};
  app::addOptions(all, ros, o);
  app::addOptions(all, run, o);
  app::addOptions(all, app::hapticRobotTable(), o.robot);
  app::addOptions(all, reports, o);
  app::addOptions(all, app::operatorTable(), o.hand);
  app::addOptions(all, app::handMotionTable(), o.motion);
  po::variables_map vm;
  app::parseCommandLine(argc, argv, all, vm);
  if (vm.count("help")) {
    out << all << "\n";
    return false;
  }
  app::notifyOptions(all, vm, {});
  app::checkOptions([&] {
    checkPeerOptions(o);
    if (o.motion.waypoints.empty() && o.motion.target == "waypoints") {
      o.motion.waypoints = app::defaultDeviceWaypoints();
    }
  });
  return true;
}

}  // namespace haptictwin::peer
