#include "urdf_xml.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <vector>

#include "haptictwin/errors.hpp"
#include "urdf_text.hpp"

namespace haptictwin::detail {
namespace {

std::string attr(const TiXmlElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? std::string(v) : std::string();
}

std::string childLink(const TiXmlElement* joint, const char* role) {
  const TiXmlElement* e = joint->FirstChildElement(role);
  return e ? attr(e, "link") : std::string();
}

struct JointXml {
  std::string name, parent, child;
  int line = 0;
};

// tinyxml's error row is 0 for some errors at the end of the text; name the real last line.
int errorLine(const TiXmlDocument& doc, const std::string& xml) {
  return doc.ErrorRow() > 0 ? doc.ErrorRow() : lastLineNumber(xml);
}

void checkLimits(const TiXmlElement* joint, const std::string& type, const std::string& where) {
  if (type != "revolute" && type != "prismatic") return;
  const std::string fix = type == "revolute"
                              ? "give lower and upper (rad), or make the joint continuous or fixed"
                              : "give lower and upper (m), or make the joint fixed";
  const TiXmlElement* limit = joint->FirstChildElement("limit");
  if (limit == nullptr) {
    throw ModelError(where + ": a " + type + " joint needs <limit lower=... upper=...>; " + fix);
  }
  if (limit->Attribute("lower") == nullptr || limit->Attribute("upper") == nullptr) {
    throw ModelError(where + ": the <limit> of a " + type +
                     " joint needs both lower and upper (urdfdom would read a missing one as 0 "
                     "and lock or cut the joint's range); " +
                     fix);
  }
}

// Each link has at most one parent joint and no joint connects a link to itself; then following
// parent joints from any link either ends at a root or comes back: a cycle. Iterative, linear.
void checkTree(const std::vector<JointXml>& joints, const std::string& source) {
  std::map<std::string, std::size_t> parent_joint;  // child link -> index in joints
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const JointXml& j = joints[i];
    const std::string where =
        source + ":" + std::to_string(j.line) + ": joint " + quoteInput(j.name);
    if (j.parent.empty() || j.child.empty()) continue;  // urdfdom names what is missing
    if (j.parent == j.child) {
      throw ModelError(where + " has link " + quoteInput(j.child) +
                       " as both parent and child, a kinematic cycle; a URDF must be a tree");
    }
    const auto [it, inserted] = parent_joint.emplace(j.child, i);
    if (!inserted) {
      const JointXml& first = joints[it->second];
      throw ModelError(where + ": link " + quoteInput(j.child) + " has two parent joints, " +
                       quoteInput(first.name) + " (line " + std::to_string(first.line) + ") and " +
                       quoteInput(j.name) + " (line " + std::to_string(j.line) +
                       "); a URDF must be a tree (each link has at most one parent joint): "
                       "remove one of them or give it another child link");
    }
  }
  constexpr int kOnPath = -1;
  std::map<std::string, int> depth;  // joints between a link and its root, or kOnPath
  std::vector<std::string> path;     // links, each the child of the next one's parent joint
  for (const JointXml& start : joints) {
    path.clear();
    std::string link = start.child;
    int above = -1;  // depth of the link above path.back(); -1 when path.back() is a root
    while (true) {
      const auto d = depth.find(link);
      if (d != depth.end() && d->second != kOnPath) {
        above = d->second;
        break;
      }
      if (d != depth.end()) {  // back on this walk's path: a cycle
        std::vector<std::string> cycle_joints;
        int line = 0;
        for (auto l = std::find(path.begin(), path.end(), link); l != path.end(); ++l) {
          const JointXml& j = joints[parent_joint.at(*l)];
          cycle_joints.push_back(j.name);
          if (line == 0 || j.line < line) line = j.line;
        }
        throw ModelError(source + ":" + std::to_string(line) + ": joints " +
                         quoteList(cycle_joints) + " form a kinematic cycle through link " +
                         quoteInput(link) + "; a URDF must be a tree");
      }
      depth.emplace(link, kOnPath);
      path.push_back(link);
      const auto up = parent_joint.find(link);
      if (up == parent_joint.end()) break;
      link = joints[up->second].parent;
    }
    for (auto l = path.rbegin(); l != path.rend(); ++l) {
      depth[*l] = ++above;
      if (above > kMaxUrdfTreeDepth) {
        const JointXml& j = joints[parent_joint.at(*l)];
        throw ModelError(source + ":" + std::to_string(j.line) + ": link " + quoteInput(*l) +
                         " is more than " + std::to_string(kMaxUrdfTreeDepth) +
                         " joints below its root, the limit on a URDF tree's depth (urdfdom "
                         "recurses once per joint)");
      }
    }
  }
}

}  // namespace

UrdfXmlIndex checkUrdfXml(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw ModelError(source + ":" + std::to_string(errorLine(doc, xml)) +
                     ": malformed XML: " + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    throw ModelError(source + ": not a URDF file: the root element is not <robot>");
  }
  UrdfXmlIndex index;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    index.link_line[attr(e, "name")] = e->Row();
  }
  std::vector<JointXml> joints;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    JointXml j{attr(e, "name"), childLink(e, "parent"), childLink(e, "child"), e->Row()};
    checkLimits(e, attr(e, "type"),
                source + ":" + std::to_string(j.line) + ": joint " + quoteInput(j.name));
    index.joint_line[j.name] = j.line;
    joints.push_back(std::move(j));
  }
  checkTree(joints, source);
  return index;
}

}  // namespace haptictwin::detail
