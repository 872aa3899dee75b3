#include "haptictwin/model/urdf_loader.hpp"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "haptictwin/errors.hpp"
#include "urdf_parse.hpp"

namespace haptictwin {
namespace {

std::string fmt(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

// Line numbers of the direct <robot>/<joint> and <robot>/<link> elements (only those are part
// of the kinematic tree; <transmission>, <gazebo>, <ros2_control> contain <joint> too).
struct XmlIndex {
  std::map<std::string, int> joint_line;
  std::map<std::string, int> link_line;
};

std::string at(const std::string& source, const std::map<std::string, int>& lines,
               const std::string& name) {
  auto it = lines.find(name);
  return it == lines.end() ? source : source + ":" + std::to_string(it->second);
}

std::string attr(const TiXmlElement* e, const char* name) {
  const char* v = e->Attribute(name);
  return v ? std::string(v) : std::string();
}

// XML syntax and the checks urdfdom does not make (or makes without saying where).
XmlIndex checkXml(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw ModelError(source + ":" + std::to_string(doc.ErrorRow()) +
                     ": malformed XML: " + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    throw ModelError(source + ": not a URDF file: the root element is not <robot>");
  }
  XmlIndex index;
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    index.link_line[attr(e, "name")] = e->Row();
  }
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const std::string name = attr(e, "name");
    const std::string type = attr(e, "type");
    const std::string where = source + ":" + std::to_string(e->Row()) + ": joint '" + name + "'";
    index.joint_line[name] = e->Row();
    if ((type == "revolute" || type == "prismatic") && e->FirstChildElement("limit") == nullptr) {
      throw ModelError(where + ": a " + type + " joint needs <limit lower=... upper=...>");
    }
  }
  return index;
}

std::string listNames(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i == 12) {
      out += ", ... (" + std::to_string(names.size()) + " in all)";
      break;
    }
    out += (i ? ", " : "") + ("'" + names[i] + "'");
  }
  return out;
}

void collectLeaves(const urdf::LinkConstSharedPtr& link, std::vector<std::string>& leaves) {
  if (link->child_links.empty()) {
    leaves.push_back(link->name);
    return;
  }
  for (const auto& child : link->child_links) collectLeaves(child, leaves);
}

std::vector<std::string> allLinkNames(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::vector<std::string> names;
  for (const auto& l : links) names.push_back(l->name);
  return names;
}

urdf::LinkConstSharedPtr findLink(const urdf::ModelInterface& model, const std::string& name,
                                  const std::string& role, const std::string& source) {
  urdf::LinkConstSharedPtr link = model.getLink(name);
  if (!link) {
    throw ModelError(source + ": " + role + " link '" + name +
                     "' is not in the URDF; links are: " + listNames(allLinkNames(model)));
  }
  return link;
}

}  // namespace

RobotModel loadRobotModelFromString(const std::string& urdf_xml, const std::string& source,
                                    const ChainSpec& spec) {
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale)) {
    throw ModelError(source + ": scale must be a positive finite number, got " + fmt(spec.scale));
  }
  const XmlIndex index = checkXml(urdf_xml, source);
  const urdf::ModelInterfaceSharedPtr model = detail::parseUrdfText(urdf_xml, source);
  if (!model->getRoot()) throw ModelError(source + ": the URDF has no root link");

  const urdf::LinkConstSharedPtr base =
      spec.base_link.empty() ? model->getRoot() : findLink(*model, spec.base_link, "base", source);
  urdf::LinkConstSharedPtr tip;
  if (spec.tip_link.empty()) {
    std::vector<std::string> leaves;
    collectLeaves(base, leaves);
    if (leaves.size() != 1) {
      throw ModelError(source + ": the tree below '" + base->name + "' has " +
                       std::to_string(leaves.size()) +
                       " leaves; choose the tip link among: " + listNames(leaves));
    }
    tip = model->getLink(leaves.front());
  } else {
    tip = findLink(*model, spec.tip_link, "tip", source);
  }

  // Walk tip -> base, then reverse.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tip; link != base;) {
    if (!link->parent_joint) {
      throw ModelError(source + ": tip link '" + tip->name + "' is not below base link '" +
                       base->name + "'");
    }
    path.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());

  std::vector<Joint> joints;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed joints since last movable
  for (const urdf::JointConstSharedPtr& uj : path) {
    const std::string where = at(source, index.joint_line, uj->name) + ": joint '" + uj->name + "'";
    const Eigen::Isometry3d X_origin =
        detail::toIsometry(uj->parent_to_joint_origin_transform, spec.scale);
    if (uj->type == urdf::Joint::FIXED) {
      pending = pending * X_origin;
      continue;
    }
    if (uj->type == urdf::Joint::FLOATING || uj->type == urdf::Joint::PLANAR ||
        uj->type == urdf::Joint::UNKNOWN) {
      throw ModelError(where +
                       ": floating, planar and unknown joints cannot be part of the chain " +
                       base->name + " -> " + tip->name);
    }
    if (uj->mimic) {
      throw ModelError(where + ": mimics joint '" + uj->mimic->joint_name +
                       "'; mimic joints inside the chain are not supported (choose a chain "
                       "without it)");
    }
    Joint j;
    j.name = uj->name;
    j.child_link = uj->child_link_name;
    j.X_PJ = pending * X_origin;
    pending = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      throw ModelError(where + ": a movable joint needs a non-zero axis, got [" + fmt(axis.x()) +
                       " " + fmt(axis.y()) + " " + fmt(axis.z()) + "]");
    }
    j.axis = axis.normalized();
    if (uj->type == urdf::Joint::CONTINUOUS) {
      j.type = JointType::kContinuous;
    } else {
      j.type = uj->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
      const double s = j.type == JointType::kPrismatic ? spec.scale : 1.0;
      j.lower = s * uj->limits->lower;
      j.upper = s * uj->limits->upper;
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper)) {
        throw ModelError(where + ": limits must be finite, got lower " + fmt(uj->limits->lower) +
                         ", upper " + fmt(uj->limits->upper));
      }
      if (j.lower > j.upper) {
        throw ModelError(where + ": lower limit " + fmt(uj->limits->lower) + " > upper limit " +
                         fmt(uj->limits->upper));
      }
    }
    if (uj->limits) {
      const double s = j.type == JointType::kPrismatic ? spec.scale : 1.0;
      j.velocity_limit = s * uj->limits->velocity;
      j.effort_limit = uj->limits->effort;
    }
    joints.push_back(std::move(j));
  }
  if (joints.empty()) {
    throw ModelError(source + ": the chain " + base->name + " -> " + tip->name +
                     " has no movable joint");
  }
  return RobotModel(model->getName(), source, base->name, tip->name, spec.scale, std::move(joints),
                    pending);
}

RobotModel loadRobotModel(const std::string& urdf_path, const ChainSpec& spec) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw ModelError(urdf_path + ": cannot open the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ModelError(urdf_path + ": error while reading the URDF file");
  const std::string xml = text.str();
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ModelError(urdf_path + ": the URDF file is empty");
  }
  return loadRobotModelFromString(xml, urdf_path, spec);
}

}  // namespace haptictwin
