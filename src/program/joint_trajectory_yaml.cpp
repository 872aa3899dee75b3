#include "haptictwin/program/joint_trajectory_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "haptictwin/io/number_text.hpp"
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"  // kDefaultJointTrajectoryTopic only

namespace haptictwin {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

// "point 3 (recording line 120, t = 1.25 s)": where a point came from, for messages.
std::string pointName(const JointProgram& program, std::size_t k) {
  std::string name = "point " + std::to_string(k);
  if (k < program.source_line.size() && k < program.source_time_s.size()) {
    name += " (recording line " + std::to_string(program.source_line[k]) +
            ", t = " + shortestText(program.source_time_s[k]) + " s)";
  }
  return name;
}

// ns as exact decimal seconds ("2147483647.999999999 s", "-0.000000001 s", "2.5 s").
std::string secondsText(std::int64_t ns) {
  // Magnitude as unsigned: -INT64_MIN does not fit int64.
  const std::uint64_t magnitude =
      ns < 0 ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  std::string text = (ns < 0 ? "-" : "") + std::to_string(magnitude / kNsPerS);
  std::string fraction = std::to_string(magnitude % kNsPerS);
  fraction.insert(0, 9 - fraction.size(), '0');
  while (!fraction.empty() && fraction.back() == '0') fraction.pop_back();
  if (!fraction.empty()) text += "." + fraction;
  return text + " s";
}

// A finite double as a YAML 1.1 float (PyYAML's resolver needs a '.' and a signed exponent; %g
// writes exponents signed): its shortest round-trip digits, ".0" added where they have no '.'.
std::string yamlFloatText(double v) {
  std::string text = shortestText(v);
  if (text.find('.') == std::string::npos) {
    const std::size_t e = text.find('e');
    text.insert(e == std::string::npos ? text.size() : e, ".0");
  }
  return text;
}

void emitTrajectory(YAML::Emitter& e, const JointProgram& program, std::int64_t start_offset_ns) {
  const std::size_t n = program.numJoints();
  if (program.q.size() != program.numPoints() * n) {
    throw std::logic_error("JointTrajectory YAML: the program's q does not hold " +
                           std::to_string(program.numPoints()) + " points of " + std::to_string(n) +
                           " joints");
  }
  e << YAML::BeginMap;
  e << YAML::Key << "header" << YAML::Value << YAML::BeginMap;  // stamp 0: start on arrival
  e << YAML::Key << "stamp" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "sec"
    << YAML::Value << 0 << YAML::Key << "nanosec" << YAML::Value << 0 << YAML::EndMap;
  e << YAML::Key << "frame_id" << YAML::Value << YAML::DoubleQuoted << "" << YAML::EndMap;
  e << YAML::Key << "joint_names" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& name : program.joint_names) e << YAML::DoubleQuoted << name;
  e << YAML::EndSeq;
  e << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
  for (std::size_t k = 0; k < program.numPoints(); ++k) {
    const RosDuration t = timeFromStartDuration(program, k, start_offset_ns);
    e << YAML::BeginMap << YAML::Key << "positions" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (std::size_t j = 0; j < n; ++j) {
      const double q = program.at(k, j);
      if (!std::isfinite(q)) {
        throw std::invalid_argument(pointName(program, k) + ": joint " + program.joint_names[j] +
                                    " position is " + shortestText(q) + ", not a finite number");
      }
      e << yamlFloatText(q);
    }
    e << YAML::EndSeq;
    for (const char* empty : {"velocities", "accelerations", "effort"}) {  // position-only point
      e << YAML::Key << empty << YAML::Value << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
    }
    e << YAML::Key << "time_from_start" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "sec" << YAML::Value << t.sec << YAML::Key << "nanosec" << YAML::Value << t.nanosec
      << YAML::EndMap << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
}

// The comment line, the document, a final newline; built whole before anything is written.
void writeDocument(std::ostream& out, const std::string& command, const std::string& file_name,
                   const JointProgram& program, std::int64_t start_offset_ns, bool as_goal) {
  YAML::Emitter e;
  // A single command-line argument is at most 128 KiB on Linux (MAX_ARG_STRLEN).
  e << YAML::Comment("Send it: " + command + " \"$(cat " +
                     (file_name.empty() ? std::string("<this file>") : file_name) +
                     ")\"  (up to 128 KiB; larger: haptictwin-program's ROS 2 delivery)");
  e << YAML::Newline;
  if (as_goal) {
    e << YAML::BeginMap << YAML::Key << "trajectory" << YAML::Value;
    emitTrajectory(e, program, start_offset_ns);
    e << YAML::EndMap;
  } else {
    emitTrajectory(e, program, start_offset_ns);
  }
  if (!e.good()) throw std::logic_error("JointTrajectory YAML: " + e.GetLastError());
  out << e.c_str() << '\n';
}

}  // namespace

RosDuration timeFromStartDuration(const JointProgram& program, std::size_t k,
                                  std::int64_t start_offset_ns) {
  const std::string fix = "; shorten the program or lower the start time (at most " +
                          secondsText(kMaxTimeFromStart_ns) +
                          ": builtin_interfaces/Duration's int32 sec)";
  if (start_offset_ns < 0 || start_offset_ns > kMaxTimeFromStart_ns) {
    throw std::runtime_error("start time " + secondsText(start_offset_ns) + " is outside [0, " +
                             secondsText(kMaxTimeFromStart_ns) + "]" + fix);
  }
  const std::int64_t program_ns = program.time_ns.at(k);
  if (program_ns < 0) {
    throw std::runtime_error(pointName(program, k) + ": time " + secondsText(program_ns) +
                             " is negative (a program starts at 0 s)");
  }
  // Both terms are now in [0, kMax] and their sum in [0, 2 kMax]: no int64 overflow.
  const std::int64_t t = program_ns > kMaxTimeFromStart_ns
                             ? kMaxTimeFromStart_ns + 1
                             : timeFromStart_ns(program, k, start_offset_ns);
  if (t > kMaxTimeFromStart_ns) {
    throw std::runtime_error(pointName(program, k) + ": time_from_start " +
                             (program_ns > kMaxTimeFromStart_ns
                                  ? "above " + secondsText(kMaxTimeFromStart_ns)
                                  : secondsText(t)) +
                             " does not fit a ROS 2 Duration" + fix);
  }
  RosDuration d;
  d.sec = static_cast<std::int32_t>(t / kNsPerS);
  d.nanosec = static_cast<std::uint32_t>(t % kNsPerS);
  return d;
}

void writeJointTrajectoryYaml(std::ostream& out, const JointProgram& program,
                              std::int64_t start_offset_ns, const std::string& file_name) {
  writeDocument(out,
                std::string("ros2 topic pub --once ") + kDefaultJointTrajectoryTopic +
                    " trajectory_msgs/msg/JointTrajectory",
                file_name, program, start_offset_ns, false);
}

void writeFollowJointTrajectoryGoalYaml(std::ostream& out, const JointProgram& program,
                                        std::int64_t start_offset_ns,
                                        const std::string& file_name) {
  writeDocument(out,
                std::string("ros2 action send_goal ") + kDefaultFollowJointTrajectoryAction +
                    " control_msgs/action/FollowJointTrajectory",
                file_name, program, start_offset_ns, true);
}

}  // namespace haptictwin
