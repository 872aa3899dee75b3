#include "haptictwin/program/joint_limits.hpp"

#include <cmath>
#include <stdexcept>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/number_text.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {
namespace {

void checkScale(double scale, const char* name) {
  if (!(scale > 0.0 && scale <= 1.0)) {
    throw std::invalid_argument(std::string(name) + " " + shortestText(scale) +
                                " is not in (0, 1] (the fraction of each limit the program may "
                                "use)");
  }
}

}  // namespace

std::vector<ProgramJointLimit> resolveProgramLimits(const RobotModel& model,
                                                    const ProgramLimitOptions& options,
                                                    std::vector<std::string>* ignored) {
  checkScale(options.velocity_scale, "velocity scale");
  checkScale(options.acceleration_scale, "acceleration scale");
  if (options.max_velocity &&
      !(*options.max_velocity > 0.0 && std::isfinite(*options.max_velocity))) {
    throw std::invalid_argument("--max-velocity " + shortestText(*options.max_velocity) +
                                " is not a finite number > 0 (rad/s or m/s)");
  }
  JointLimitsYaml yaml;
  if (!options.joint_limits_yaml.empty()) yaml = readJointLimitsYaml(options.joint_limits_yaml);
  std::vector<std::string> chain;
  for (const Joint& j : model.getJoints()) chain.push_back(j.name);
  const auto list = [](const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size() && i < 4; ++i) {
      s += (i ? ", " : "") + quoteInput(names[i]);
    }
    if (names.size() > 4) s += ", ... (" + std::to_string(names.size()) + ")";
    return s;
  };
  for (const auto& [name, entry] : yaml.joints) {
    if (model.findJointIndex(name)) continue;
    const std::string hint = didYouMean(name, chain);
    if (!hint.empty()) {
      throw std::runtime_error(yaml.source + ":" + std::to_string(entry.line) + ": joint " +
                               quoteInput(name) + " is not a joint of the chain of " +
                               shownPath(model.getSource()) + "; " + hint);
    }
    if (ignored != nullptr) ignored->push_back(name);
  }
  // A close name was refused above: a file with none of the chain's joints is another robot's.
  if (!yaml.joints.empty()) {
    std::vector<std::string> named;
    bool any = false;
    for (const auto& entry : yaml.joints) {
      named.push_back(entry.first);
      if (model.findJointIndex(entry.first)) any = true;
    }
    if (!any) {
      throw std::runtime_error(yaml.source + ": none of its joints (" + list(named) +
                               ") is in the chain of " + shownPath(model.getSource()) + " (" +
                               list(chain) + "): is this the file for " +
                               quoteInput(model.getRobotName()) + "?");
    }
  }
  std::vector<ProgramJointLimit> out;
  for (const Joint& j : model.getJoints()) {
    // Every limit given by the user is in the URDF's units: prismatic ones scale as the URDF's.
    const double scale = j.type == JointType::kPrismatic ? model.getScale() : 1.0;
    ProgramJointLimit l;
    l.joint = j.name;
    const auto it = yaml.joints.find(j.name);
    const JointLimitsYamlEntry* entry = it == yaml.joints.end() ? nullptr : &it->second;
    const std::string at = entry ? yaml.source + ":" + std::to_string(entry->line) : "";
    const char* unit = velocityUnit(j.type);
    if (entry && j.type == JointType::kPrismatic &&
        (entry->max_velocity_in_degrees || entry->max_acceleration_in_degrees)) {
      const bool v = entry->max_velocity_in_degrees;
      throw std::runtime_error(
          yaml.source + ":" +
          std::to_string(v ? entry->max_velocity_line : entry->max_acceleration_line) + ": joint " +
          quoteInput(j.name) + ", " + (v ? "max_velocity" : "max_acceleration") +
          ": !degrees on a prismatic joint (its limits are in m/s, m/s^2): remove the tag");
    }
    const bool yaml_above_urdf = entry && entry->max_velocity && j.velocity_limit > 0.0 &&
                                 scale * *entry->max_velocity > j.velocity_limit;
    if (entry && entry->max_velocity && !yaml_above_urdf) {
      l.max_velocity = scale * *entry->max_velocity;
      l.velocity_source = at;
    } else if (yaml_above_urdf) {
      l.max_velocity = j.velocity_limit;
      l.velocity_source = "URDF";
      l.note = "the YAML's " + shortestText(scale * *entry->max_velocity) + " " + unit + " (" +
               yaml.source + ":" + std::to_string(entry->max_velocity_line) +
               ") is above the URDF's " + shortestText(j.velocity_limit) + " " + unit +
               ": the URDF's is used";
    } else if (j.velocity_limit > 0.0) {
      l.max_velocity = j.velocity_limit;  // the loader scaled it
      l.velocity_source = "URDF";
    } else if (options.max_velocity) {
      l.max_velocity = scale * *options.max_velocity;
      l.velocity_source = "--max-velocity";
    } else {
      throw std::runtime_error(
          shownPath(model.getSource()) + ": joint " + quoteInput(j.name) +
          " has no velocity limit (no <limit velocity> > 0 in the URDF" +
          (yaml.source.empty() ? "" : ", no max_velocity in " + yaml.source) +
          "): add <limit velocity=\"...\"/> to the joint in the URDF, or give --max-velocity "
          "(rad/s or m/s) for the joints without one");
    }
    l.max_velocity *= options.velocity_scale;
    if (entry && entry->max_acceleration) {
      l.max_acceleration = scale * *entry->max_acceleration * options.acceleration_scale;
      l.acceleration_source = at;
    }
    out.push_back(l);
  }
  return out;
}

}  // namespace haptictwin
