#include "haptictwin/model/urdf_loader.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/model_limits.hpp"
#include "urdf_parse.hpp"
#include "urdf_text.hpp"

namespace haptictwin {
namespace {

std::string at(const std::string& source, const std::map<std::string, int>& lines,
               const std::string& name) {
  auto it = lines.find(name);
  return it == lines.end() ? source : source + ":" + std::to_string(it->second);
}

// Most link names an error lists (the leaves of a tree, after the closest names when a link is
// not found, or to choose a tip among); then "... (N in all)".
constexpr std::size_t kMaxListedLinks = 8;

// `names` sorted, at most kMaxListedLinks of them.
std::string listNames(std::vector<std::string> names) {
  std::sort(names.begin(), names.end());
  return detail::quoteList(names, kMaxListedLinks);
}

// The leaves of the tree below `base`, depth first with an explicit stack (a chain of 100,000
// links must not overflow the call stack). checkUrdfXml has refused cycles, so this ends.
std::vector<std::string> collectLeaves(const urdf::LinkConstSharedPtr& base) {
  std::vector<std::string> leaves;
  std::vector<urdf::LinkConstSharedPtr> stack{base};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    if (link->child_links.empty()) leaves.push_back(link->name);
    for (auto c = link->child_links.rbegin(); c != link->child_links.rend(); ++c) {
      stack.push_back(*c);
    }
  }
  return leaves;
}

std::vector<std::string> allLinkNames(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::vector<std::string> names;
  for (const auto& l : links) names.push_back(l->name);
  return names;
}

// `names` with those sharing the longest prefix with `typed` first ('r_gripper' lists the
// right gripper's leaves before the casters'), then by name.
std::vector<std::string> byCommonPrefix(const std::string& typed, std::vector<std::string> names) {
  const auto common = [&typed](const std::string& n) {
    return std::mismatch(typed.begin(), typed.end(), n.begin(), n.end()).first - typed.begin();
  };
  std::sort(names.begin(), names.end(), [&common](const std::string& a, const std::string& b) {
    const auto ca = common(a), cb = common(b);
    return ca != cb ? ca > cb : a < b;
  });
  return names;
}

// "closest 'a', 'b'" or "no link has a similar name".
std::string closestLinks(const std::string& name, const std::vector<std::string>& links) {
  const std::vector<std::string> closest = closestNames(name, links);
  return closest.empty() ? "no link has a similar name" : "closest " + detail::quoteList(closest);
}

// A base or tip link that is not in the URDF: the closest names, then the links a user
// usually means (a tip: the leaves, the links that are no joint's parent; a base: the root),
// each list bounded so that a URDF of 100,000 links gives a short message.
urdf::LinkConstSharedPtr findLink(const urdf::ModelInterface& model, const std::string& name,
                                  const std::string& role, const std::string& source) {
  urdf::LinkConstSharedPtr link = model.getLink(name);
  if (link) return link;
  const std::vector<std::string> links = allLinkNames(model);
  const std::string count = std::to_string(links.size()) + " links in the URDF";
  std::string usual = count;
  if (role == "tip" && model.getRoot()) {
    usual =
        "the tree's leaves (tips of chains): " +
        detail::quoteList(byCommonPrefix(name, collectLeaves(model.getRoot())), kMaxListedLinks) +
        "; " + count;
  } else if (model.getRoot()) {
    usual = "the tree's root (the usual base): " + quoteInput(model.getRoot()->name) + "; " + count;
  }
  throw ModelError(source + ": " + role + " link " + quoteInput(name) +
                   " is not in the URDF: " + closestLinks(name, links) + "; " + usual);
}

}  // namespace

RobotModel loadRobotModelFromString(const std::string& urdf_xml, const std::string& urdf_source,
                                    const ChainSpec& spec) {
  // Every message names the source as shown (a path may be binary); the model keeps it as given.
  const std::string source = shownPath(urdf_source);
  checkModelScale(spec.scale, source);
  const detail::ParsedUrdf parsed = detail::parseUrdf(urdf_xml, source);
  const urdf::ModelInterfaceSharedPtr& model = parsed.model;
  const detail::UrdfXmlIndex& index = parsed.index;
  if (!model->getRoot()) throw ModelError(source + ": the URDF has no root link");

  const urdf::LinkConstSharedPtr base =
      spec.base_link.empty() ? model->getRoot() : findLink(*model, spec.base_link, "base", source);
  urdf::LinkConstSharedPtr tip;
  if (spec.tip_link.empty()) {
    const std::vector<std::string> leaves = collectLeaves(base);
    if (leaves.size() != 1) {
      throw ModelError(source + ": the tree below " + quoteInput(base->name) + " has " +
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
      throw ModelError(source + ": tip link " + quoteInput(tip->name) + " is not below base link " +
                       quoteInput(base->name));
    }
    path.push_back(link->parent_joint);
    if (path.size() > model->joints_.size()) {  // only on a cycle, which checkUrdfXml refuses
      throw ModelError(source + ": the path from tip link " + quoteInput(tip->name) +
                       " to the base does not end (a kinematic cycle)");
    }
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());

  std::vector<Joint> joints;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();  // fixed joints since last movable
  const std::string scaled =
      spec.scale == 1.0 ? "" : " at scale " + detail::formatValue(spec.scale);
  for (const urdf::JointConstSharedPtr& uj : path) {
    const std::string where =
        at(source, index.joint_line, uj->name) + ": joint " + quoteInput(uj->name);
    const Eigen::Isometry3d X_origin =
        detail::toIsometry(uj->parent_to_joint_origin_transform, spec.scale);
    if (!X_origin.matrix().allFinite()) throw ModelError(where + ": origin is not finite");
    checkModelLength(X_origin.translation().stableNorm(), "origin distance" + scaled, where);
    if (uj->type == urdf::Joint::FIXED) {
      pending = pending * X_origin;
      continue;
    }
    if (uj->type == urdf::Joint::FLOATING || uj->type == urdf::Joint::PLANAR ||
        uj->type == urdf::Joint::UNKNOWN) {
      throw ModelError(where +
                       ": floating, planar and unknown joints cannot be part of the chain " +
                       shownInput(base->name) + " -> " + shownInput(tip->name));
    }
    if (uj->mimic) {
      throw ModelError(where + ": mimics joint " + quoteInput(uj->mimic->joint_name) +
                       "; mimic joints inside the chain are not supported (choose a chain "
                       "without it)");
    }
    Joint j;
    j.name = uj->name;
    j.child_link = uj->child_link_name;
    j.X_PJ = pending * X_origin;
    pending = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    checkJointAxis(axis, where);
    j.axis = axis.stableNormalized();
    if (uj->type == urdf::Joint::CONTINUOUS) {
      j.type = JointType::kContinuous;
    } else {
      j.type = uj->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
      const double s = j.type == JointType::kPrismatic ? spec.scale : 1.0;
      j.lower = s * uj->limits->lower;
      j.upper = s * uj->limits->upper;
    }
    if (uj->limits) {
      const double s = j.type == JointType::kPrismatic ? spec.scale : 1.0;
      j.velocity_limit = s * uj->limits->velocity;
      j.effort_limit = uj->limits->effort;
    }
    checkJointValues(j, where + (j.type == JointType::kPrismatic ? scaled : ""));
    joints.push_back(std::move(j));
  }
  if (joints.empty()) {
    throw ModelError(source + ": the chain " + shownInput(base->name) + " -> " +
                     shownInput(tip->name) + " has no movable joint");
  }
  return RobotModel(model->getName(), urdf_source, base->name, tip->name, spec.scale,
                    std::move(joints), pending);
}

RobotModel loadRobotModel(const std::string& urdf_path, const ChainSpec& spec) {
  return loadRobotModelFromString(detail::readUrdfFile(urdf_path), urdf_path, spec);
}

}  // namespace haptictwin
