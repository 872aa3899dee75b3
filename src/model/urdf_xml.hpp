// Internal: the checks on a URDF's XML that urdfdom does not make, or makes without saying
// where, run before urdfdom sees the text (urdfdom takes a link with two parent joints silently,
// and the loader's walks would not end on a cycle).
#pragma once

#include <map>
#include <string>

namespace haptictwin::detail {

/// Most joints between a link and its root. The corpus reaches 15 (pr2); urdfdom recurses once
/// per level and overflowed an 8 MiB stack at about 150,000.
inline constexpr int kMaxUrdfTreeDepth = 1000;

/// Line numbers of the direct <robot>/<joint> and <robot>/<link> elements (only those are part
/// of the kinematic tree; <transmission>, <gazebo>, <ros2_control> contain <joint> too).
struct UrdfXmlIndex {
  std::map<std::string, int> joint_line;
  std::map<std::string, int> link_line;
};

/// Parses `xml` (already through checkUrdfText) with tinyxml and checks: well-formed XML, a
/// <robot> root, <limit lower=.. upper=..> on every revolute and prismatic joint, and a tree
/// (no joint from a link to itself, no link with two parent joints, no cycle of joints) at most
/// kMaxUrdfTreeDepth deep. Throws
/// ModelError "<source>:<line>: ..." naming the joints and links.
UrdfXmlIndex checkUrdfXml(const std::string& xml, const std::string& source);

}  // namespace haptictwin::detail
