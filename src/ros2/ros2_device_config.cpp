#include "haptictwin/ros2/ros2_device_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "haptictwin/ros2/ros2_names.hpp"

namespace haptictwin {
namespace {

[[noreturn]] void throwUnknown(const char* what, const std::string& text, const char* first,
                               const char* second) {
  throw std::invalid_argument(std::string(what) + " " + quoteInput(text) + " is not known" +
                              knownAndClosest(text, {first, second}));
}

void checkFrame(const char* field, const std::string& frame) {
  if (frame.empty()) {
    throw std::invalid_argument(std::string(field) +
                                " is empty: give the TF frame name (e.g. 'base_link', 'tool0')");
  }
}

}  // namespace

const char* toString(FlangePoseSource source) {
  return source == FlangePoseSource::kPoseStamped ? "pose" : "joint-states";
}

FlangePoseSource parseFlangePoseSource(const std::string& text) {
  for (const FlangePoseSource s : {FlangePoseSource::kJointState, FlangePoseSource::kPoseStamped})
    if (text == toString(s)) return s;
  throwUnknown("flange pose source", text, toString(FlangePoseSource::kJointState),
               toString(FlangePoseSource::kPoseStamped));
}

const char* toString(WrenchAxes axes) {
  return axes == WrenchAxes::kBase ? "base" : "flange";
}

WrenchAxes parseWrenchAxes(const std::string& text) {
  for (const WrenchAxes a : {WrenchAxes::kFlange, WrenchAxes::kBase})
    if (text == toString(a)) return a;
  throwUnknown("wrench axes", text, toString(WrenchAxes::kFlange), toString(WrenchAxes::kBase));
}

const char* toString(Ros2Reliability reliability) {
  return reliability == Ros2Reliability::kReliable ? "reliable" : "best-effort";
}

Ros2Reliability parseRos2Reliability(const std::string& text) {
  for (const Ros2Reliability r : {Ros2Reliability::kBestEffort, Ros2Reliability::kReliable})
    if (text == toString(r)) return r;
  throwUnknown("reliability", text, toString(Ros2Reliability::kBestEffort),
               toString(Ros2Reliability::kReliable));
}

void Ros2DeviceConfig::validate() const {
  // The range check only (nullptr: ROS_DOMAIN_ID is read when the device is made).
  resolveRos2DomainId(domain_id, nullptr);
  checkRos2TopicName("wrench_topic", wrench_topic);
  checkRos2TopicName("target_topic", target_topic);
  checkRos2TopicName("twin_joint_state_topic", twin_joint_state_topic);
  checkRos2TopicName("tf_topic", tf_topic);
  checkRos2TopicName("description_topic", description_topic);
  if (pose_source == FlangePoseSource::kJointState) {
    checkRos2TopicName("joint_state_topic", joint_state_topic);
    if (robot.model.empty()) {
      throw std::invalid_argument(
          "robot.model is empty: the joint-states pose source needs the haptic robot's model "
          "(a built-in name such as 'ur16e' or a URDF file)");
    }
  } else {
    checkRos2TopicName("pose_topic", pose_topic);
  }
  checkFrame("sensor_frame", sensor_frame);
  checkFrame("base_frame", base_frame);
  if (!std::isfinite(max_pose_age_s) || max_pose_age_s <= 0.0) {
    throw std::invalid_argument("max_pose_age_s " + std::to_string(max_pose_age_s) +
                                " must be a positive number of seconds (e.g. 0.05)");
  }
  if (!std::isfinite(reconnect_timeout_s) || reconnect_timeout_s <= 0.0) {
    throw std::invalid_argument("reconnect_timeout_s " + std::to_string(reconnect_timeout_s) +
                                " must be a positive number of seconds (e.g. 1)");
  }
  if (!std::isfinite(viewer_rate_hz) || viewer_rate_hz < 0.0) {
    throw std::invalid_argument("viewer_rate_hz " + std::to_string(viewer_rate_hz) +
                                " must be finite and >= 0 Hz (0: every cycle)");
  }
}

}  // namespace haptictwin
