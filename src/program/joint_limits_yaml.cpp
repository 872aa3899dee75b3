#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "haptictwin/program/joint_limits.hpp"

namespace haptictwin {
namespace {

/// Largest joint_limits YAML read (bytes): a robot's file is a few kB.
constexpr std::size_t kMaxJointLimitsYamlBytes = 4 * 1024 * 1024;
/// Most joints in one file.
constexpr std::size_t kMaxJointLimitsJoints = 1000;

// Per joint: the has_* keys (bool) and the values (numbers); MoveIt's and ros2_control's keys.
const std::vector<std::string>& flagKeys() {
  static const std::vector<std::string> k = {"has_position_limits",
                                             "has_velocity_limits",
                                             "has_acceleration_limits",
                                             "has_deceleration_limits",
                                             "has_jerk_limits",
                                             "has_effort_limits",
                                             "angle_wraps",
                                             "has_soft_limits"};
  return k;
}
const std::vector<std::string>& valueKeys() {
  static const std::vector<std::string> k = {"min_position",     "max_position",     "max_velocity",
                                             "max_acceleration", "max_deceleration", "max_jerk",
                                             "max_effort",       "k_position",       "k_velocity",
                                             "soft_lower_limit", "soft_upper_limit"};
  return k;
}

std::string at(const std::string& source, const YAML::Node& node) {
  return source + ":" + std::to_string(node.Mark().line + 1) + ": ";
}

std::string text(const YAML::Node& node) {
  return node.IsScalar() ? quoteInput(node.Scalar()) : std::string("a YAML map or list");
}

// yaml-cpp's Tag(): "?" for a plain scalar, "!" for a quoted one, the expanded URI for `!!x`.
const char* const kPlain = "?";
const char* const kQuoted = "!";
const std::string kCoreTag = "tag:yaml.org,2002:";

/// The tag as written (`!!float` for the core's, `!degrees` for a local one).
std::string shownTag(const std::string& tag) {
  if (tag.rfind(kCoreTag, 0) == 0) return "!!" + tag.substr(kCoreTag.size());
  return tag;
}

/// How a number's tag converts it to the value's unit: 1 (none, !radians, !!float, !!int), or
/// pi/180 (!degrees, xacro's load_yaml convention). Throws for a quoted string or another tag.
double tagFactor(const std::string& where, const std::string& name, const YAML::Node& v,
                 bool* degrees) {
  const std::string& tag = v.Tag();
  *degrees = false;
  if (tag == kPlain || tag == "!radians" || tag == kCoreTag + "float" || tag == kCoreTag + "int") {
    return 1.0;
  }
  if (tag == "!degrees") {
    *degrees = true;
    return M_PI / 180.0;
  }
  if (tag == kQuoted || tag == kCoreTag + "str") {
    throw std::runtime_error(where + name + ": " + text(v) +
                             " is a string (quoted or !!str), not a number: write it unquoted");
  }
  throw std::runtime_error(where + name + ": tag " + quoteInput(shownTag(tag)) +
                           " is not understood (accepted: !degrees, !radians, !!float, !!int, "
                           "or none)");
}

/// Throws when `map` has a key twice (yaml-cpp keeps both, in order), naming both lines.
void refuseRepeatedKeys(const std::string& source, const YAML::Node& map, const std::string& what) {
  std::map<std::string, int> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const auto [first, inserted] = seen.emplace(it->first.Scalar(), it->first.Mark().line + 1);
    if (!inserted) {
      throw std::runtime_error(at(source, it->first) + what + "key " +
                               quoteInput(it->first.Scalar()) + " again (first on line " +
                               std::to_string(first->second) + "): keep one");
    }
  }
}

JointLimitsYamlEntry readJoint(const std::string& source, const std::string& joint,
                               const YAML::Node& key, const YAML::Node& map) {
  if (!map.IsMap()) {
    throw std::runtime_error(at(source, key) + "joint " + quoteInput(joint) +
                             ": expected a map of limits (has_velocity_limits: true, "
                             "max_velocity: ...)");
  }
  std::vector<std::string> known = flagKeys();
  known.insert(known.end(), valueKeys().begin(), valueKeys().end());
  refuseRepeatedKeys(source, map, "joint " + quoteInput(joint) + ": ");
  std::map<std::string, bool> flags;
  std::map<std::string, std::pair<double, YAML::Node>> values;
  std::map<std::string, bool> in_degrees;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string where = at(source, it->first) + "joint " + quoteInput(joint) + ", ";
    const YAML::Node v = it->second;  // a copy: it->second is a member of a temporary proxy
    const bool is_flag = std::find(flagKeys().begin(), flagKeys().end(), name) != flagKeys().end();
    const bool is_value =
        std::find(valueKeys().begin(), valueKeys().end(), name) != valueKeys().end();
    if (!is_flag && !is_value) {
      throw std::runtime_error(where + "unknown key " + quoteInput(name) +
                               knownAndClosest(name, known));
    }
    if (is_flag) {
      bool b = false;
      if (v.IsScalar() && v.Tag() != kPlain && v.Tag() != kCoreTag + "bool") {
        throw std::runtime_error(where + name + ": " + text(v) + " is " +
                                 (v.Tag() == kQuoted ? std::string("quoted")
                                                     : "tagged " + quoteInput(shownTag(v.Tag()))) +
                                 ", not true or false: write true or false unquoted, untagged");
      }
      if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) {
        throw std::runtime_error(where + name + ": " + text(v) + " is not true or false");
      }
      flags[name] = b;
    } else {
      double d = 0.0;
      bool degrees = false;
      const double factor = v.IsScalar() ? tagFactor(where, name, v, &degrees) : 1.0;
      if (!v.IsScalar() || !YAML::convert<double>::decode(v, d) || !std::isfinite(d)) {
        throw std::runtime_error(where + name + ": " + text(v) + " is not a finite number");
      }
      values.emplace(name, std::make_pair(d * factor, v));
      in_degrees[name] = degrees;
    }
  }
  JointLimitsYamlEntry e;
  e.line = key.Mark().line + 1;
  // A limit is used when its has_*_limits is true, as MoveIt and ros2_control read it.
  auto limit = [&](const std::string& has, const std::string& max,
                   const char* unit) -> std::optional<double> {
    const auto flag = flags.find(has);
    const auto value = values.find(max);
    const std::string where = at(source, key) + "joint " + quoteInput(joint) + ", ";
    if (flag == flags.end()) {
      if (value != values.end()) {
        throw std::runtime_error(at(source, value->second.second) + "joint " + quoteInput(joint) +
                                 ": " + max + " without " + has +
                                 ": true (MoveIt and ros2_control ignore it): add " + has +
                                 ": true");
      }
      return std::nullopt;
    }
    if (!flag->second) return std::nullopt;
    if (value == values.end()) {
      throw std::runtime_error(where + has + ": true without " + max + " (" + unit +
                               "): add it, or set " + has + ": false");
    }
    if (!(value->second.first > 0.0)) {
      throw std::runtime_error(at(source, value->second.second) + "joint " + quoteInput(joint) +
                               ", " + max + ": " + shortestText(value->second.first) +
                               " is not > 0 (" + unit + ")");
    }
    (max == "max_velocity" ? e.max_velocity_line : e.max_acceleration_line) =
        value->second.second.Mark().line + 1;
    (max == "max_velocity" ? e.max_velocity_in_degrees : e.max_acceleration_in_degrees) =
        in_degrees[max];
    return value->second.first;
  };
  e.max_velocity = limit("has_velocity_limits", "max_velocity", "rad/s or m/s");
  e.max_acceleration = limit("has_acceleration_limits", "max_acceleration", "rad/s^2 or m/s^2");
  return e;
}

}  // namespace

JointLimitsYaml readJointLimitsYaml(const std::string& path) {
  JointLimitsYaml out;
  out.source = shownPath(path);
  std::ifstream in = openTextInput(path, "a joint_limits YAML (joint_limits: <joint>: ...)");
  std::string content;
  char buf[65536];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    content.append(buf, static_cast<std::size_t>(in.gcount()));
    if (content.size() > kMaxJointLimitsYamlBytes) {
      throw std::runtime_error(out.source + ": larger than " +
                               std::to_string(kMaxJointLimitsYamlBytes) +
                               " bytes: not a joint_limits YAML");
    }
  }
  YAML::Node root;
  try {
    root = YAML::Load(content);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(out.source + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
  YAML::Node limits;
  if (root.IsMap()) {
    refuseRepeatedKeys(out.source, root, "top-level ");
    limits = root["joint_limits"];
    if (!limits && root["robot_description_planning"].IsMap()) {
      refuseRepeatedKeys(out.source, root["robot_description_planning"],
                         "robot_description_planning: ");
      limits = root["robot_description_planning"]["joint_limits"];
    }
  }
  if (!limits || !limits.IsMap()) {
    std::string hint;
    if (root.IsMap()) {
      std::vector<std::string> keys;
      for (auto it = root.begin(); it != root.end(); ++it) {
        if (it->first.IsScalar()) keys.push_back(it->first.Scalar());
      }
      for (const std::string& k : keys) {
        if (!didYouMean(k, {"joint_limits"}).empty()) hint = " (" + quoteInput(k) + "?)";
      }
    }
    throw std::runtime_error(out.source + ":" +
                             std::to_string(std::max(1, (limits ? limits : root).Mark().line + 1)) +
                             ": no map 'joint_limits:'" + hint +
                             " (expected joint_limits: <joint>: {has_velocity_limits: true, "
                             "max_velocity: ...}, MoveIt's joint_limits.yaml)");
  }
  if (limits.size() > kMaxJointLimitsJoints) {
    throw std::runtime_error(out.source + ": more than " + std::to_string(kMaxJointLimitsJoints) +
                             " joints");
  }
  for (auto it = limits.begin(); it != limits.end(); ++it) {
    if (!it->first.IsScalar()) {
      throw std::runtime_error(at(out.source, it->first) + "a joint's name must be a string");
    }
    const std::string joint = it->first.Scalar();
    const auto [entry, inserted] =
        out.joints.emplace(joint, readJoint(out.source, joint, it->first, it->second));
    if (!inserted) {
      throw std::runtime_error(at(out.source, it->first) + "joint " + quoteInput(joint) +
                               " again (first on line " + std::to_string(entry->second.line) + ")");
    }
  }
  return out;
}

}  // namespace haptictwin
