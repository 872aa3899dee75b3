// The limits a robot program must respect, per joint: velocity from the URDF's <limit velocity>
// (or a ROS joint_limits YAML, or the --max-velocity fallback), acceleration only from the YAML
// (URDF has none). Units follow the model: rad/s, rad/s^2 for revolute joints; m/s, m/s^2 for
// prismatic ones, scaled with the model as its positions are (docs/program.md, "Limits").
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "haptictwin/model/robot_model.hpp"

namespace haptictwin {

/// One joint's entry of a ROS joint_limits YAML (MoveIt's joint_limits.yaml, ros2_control's
/// joint_limits: `joint_limits: <joint>: {has_velocity_limits, max_velocity,
/// has_acceleration_limits, max_acceleration, ...}`), in the URDF's unscaled units. A value
/// tagged `!degrees` (ur_description's form, which xacro's load_yaml converts) is stored converted
/// to radians (x pi/180); `!radians`, `!!float`, `!!int` and no tag are taken as written.
struct JointLimitsYamlEntry {
  std::optional<double> max_velocity;        ///< rad/s or m/s; set when has_velocity_limits: true
  std::optional<double> max_acceleration;    ///< rad/s^2 or m/s^2; when has_acceleration_limits
  std::uint64_t line = 0;                    ///< line of the joint's key in the file (1-based)
  std::uint64_t max_velocity_line = 0;       ///< line of max_velocity's value, when used
  std::uint64_t max_acceleration_line = 0;   ///< line of max_acceleration's value, when used
  bool max_velocity_in_degrees = false;      ///< written `!degrees` (only for a revolute joint)
  bool max_acceleration_in_degrees = false;  ///< written `!degrees` (only for a revolute joint)
};

/// A parsed joint_limits YAML: its joints by name, and the file for messages.
struct JointLimitsYaml {
  std::string source;
  std::map<std::string, JointLimitsYamlEntry> joints;
};

/// Reads a joint_limits YAML (yaml-cpp). The joints are under the top-level `joint_limits` key
/// (also accepted under `robot_description_planning`, ros2_control's parameter form). Known keys
/// per joint: has_position_limits, min_position, max_position, has_velocity_limits, max_velocity,
/// has_acceleration_limits, max_acceleration, has_deceleration_limits, max_deceleration,
/// has_jerk_limits, max_jerk, has_effort_limits, max_effort, angle_wraps, and ros2_control's
/// soft limits has_soft_limits, k_position, k_velocity, soft_lower_limit, soft_upper_limit (read,
/// only velocity and acceleration used). Throws std::runtime_error "file:line: ..." for a YAML
/// syntax error, no joint_limits map, a key repeated in a joint's map or at the top level (both
/// lines), an unknown key (did you mean), a has_* that is not a bool, a number that is quoted or
/// !!str or has a tag other than !degrees/!radians/!!float/!!int, a limit that is not a finite
/// number > 0, a has_*_limits: true without its max_*.
JointLimitsYaml readJointLimitsYaml(const std::string& path);

/// The limits the program is checked and retimed against, for one joint of the model.
struct ProgramJointLimit {
  std::string joint;
  double max_velocity = 0.0;      ///< rad/s or m/s (scaled), > 0, already times velocity_scale
  double max_acceleration = 0.0;  ///< rad/s^2 or m/s^2 (scaled), times acceleration_scale; 0: none
  std::string velocity_source;    ///< "URDF", "limits.yaml:12", "--max-velocity"
  std::string acceleration_source;  ///< "limits.yaml:14", or "" when there is none
  /// "" or why a given limit was not used, e.g. "the YAML's 3.5 rad/s (limits.yaml:5) is above
  /// the URDF's 2.175 rad/s: the URDF's is used".
  std::string note;
};

/// Where the limits come from beyond the URDF.
struct ProgramLimitOptions {
  std::string joint_limits_yaml;       ///< "" for none
  std::optional<double> max_velocity;  ///< rad/s or m/s: only for joints the URDF leaves without
  double velocity_scale = 1.0;         ///< (0, 1]: the fraction of each limit the program may use
  double acceleration_scale = 1.0;     ///< (0, 1]
};

/// One limit per joint of `model`, in chain order. The velocity limit is the lower of the YAML's
/// max_velocity and the URDF's <limit velocity> (the URDF's is the robot's rating): a lower YAML
/// value replaces the URDF's (velocity_source names the YAML's file:line), a higher one is not
/// used and ProgramJointLimit::note says so. A joint with neither takes options.max_velocity,
/// and without it throws std::runtime_error naming the joint, the URDF (model.getSource()) and
/// both fixes (a <limit velocity> in the URDF, or --max-velocity). YAML joints that are not in
/// the model's chain are returned in *ignored (they may be a gripper's); a YAML joint whose name
/// is no joint of the chain but close to one is refused ("did you mean"), and so is a YAML none
/// of whose joints is in the chain (the wrong robot's file). A `!degrees` limit on a prismatic
/// joint is refused (file:line). Prismatic limits of the YAML are scaled by model.getScale() as
/// the URDF's are.
std::vector<ProgramJointLimit> resolveProgramLimits(const RobotModel& model,
                                                    const ProgramLimitOptions& options,
                                                    std::vector<std::string>* ignored = nullptr);

}  // namespace haptictwin
