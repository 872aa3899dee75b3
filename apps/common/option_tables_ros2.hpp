// The option table of the ROS 2 device (Ros2DeviceConfig, docs/ros2.md): one --ros2-* option per
// field, for haptictwin-node's command line and config files alike.
#pragma once

#include "haptictwin/ros2/ros2_device_config.hpp"
#include "haptictwin/ros2/ros2_domain.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

/// --ros2-domain: 0 to kMaxRos2DomainId; its default, -1, takes ROS_DOMAIN_ID as ROS 2 does,
/// and reads back as no value (no default in --help: the help says it). The one entry of the
/// device (Ros2DeviceConfig) and of haptictwin-program's delivery.
template <class S>
OptionEntry<S> ros2DomainEntry(int S::*m, const char* member) {
  OptionEntry<S> e = makeEntry<S>(
      "ros2-domain", member, kDimensionless,
      "DDS domain of the ROS 2 graph (0 to " + std::to_string(kMaxRos2DomainId) +
          "); default: ROS_DOMAIN_ID from the environment, 0 when it is unset (as ROS 2 does)",
      OptionKind::kCount);
  e.set = [m](S& s, const std::string& t) {
    s.*m = static_cast<int>(parseCount("", t, 0, kMaxRos2DomainId));
  };
  e.get = [m](const S& s) { return s.*m < 0 ? std::string() : std::to_string(s.*m); };
  e.shown = e.get;
  return e;
}

/// --ros2-domain, the subscriptions' topics, QoS and frames, the pose source, the publications'
/// topics, --ros2-tf-prefix and --ros2-viewer-rate. The haptic robot's model (robot) is not
/// here: the node's --haptic-robot options (hapticRobotSpecTable) set it.
const OptionTable<Ros2DeviceConfig>& ros2DeviceTable();

/// config.validate() and, for the joint-states pose source, the haptic robot's model loaded and
/// checkBaseFrame(): at the parse, before any file. An error (which names a field by its C++ name,
/// "wrench_topic") is rethrown naming the option instead ("--ros2-wrench-topic"), so that no
/// message shows a C++ field ("robot.model" -> "--haptic-robot"). Throws std::invalid_argument,
/// ModelError (a bad --haptic-robot).
void validateRos2Options(const Ros2DeviceConfig& config);

/// `message` with every Ros2DeviceConfig field name in it replaced by its option
/// ("base_frame" -> "--ros2-base-frame"): for the device's own refusals too.
std::string nameRos2Options(std::string message);

}  // namespace haptictwin::app
