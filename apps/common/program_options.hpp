// haptictwin-program's options (docs/program.md): the session CSV, the model (the shared model
// entries), the program's tolerance, limits and start time, the outputs and the ROS 2 delivery,
// each with its unit and range in one table.
#pragma once

#include <boost/program_options.hpp>
#include <ostream>
#include <string>

#include "app_options.hpp"
#include "haptictwin/ros2/joint_trajectory_publisher.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

struct ProgramOptions {
  std::string input;                ///< the session CSV (positional, or --input)
  ModelOptions model;               ///< --model / --urdf / --base / --tip / --scale
  bool model_given = false;         ///< any model option typed: else the session's JSON names it
  double tolerance = 1e-3;          ///< rad or m: the waypoints' tolerance (0: every row)
  std::string joint_limits;         ///< ROS joint_limits YAML ("" for none)
  double max_velocity = 0.0;        ///< rad/s or m/s: fallback for joints without a limit; 0 none
  double velocity_scale = 1.0;      ///< (0, 1]
  double acceleration_scale = 1.0;  ///< (0, 1]
  double start_time_s = 2.0;        ///< s: time_from_start of the first point
  std::string output;               ///< stem; "" -> the input's stem + ".program"
  bool plot = true;
  bool ros2_publish = false;
  std::string ros2_topic = kDefaultJointTrajectoryTopic;
  int ros2_domain = -1;                ///< -1: ROS_DOMAIN_ID
  double ros2_match_timeout_s = 10.0;  ///< s
  double ros2_ack_timeout_s = 10.0;    ///< s
};

/// The model options haptictwin-program takes: modelOptionTable() without --q0 and
/// --clamp-initial (a program has no initial state).
const OptionTable<ModelOptions>& programModelTable();
/// Every option of haptictwin-program but the model's: --input ... --ros2-ack-timeout.
const OptionTable<ProgramOptions>& programOptionTable();

/// Parses argv (the session CSV positional or --input; --config as the other apps) into `o`.
/// False after --help or --list-models (printed on `out`). Throws CommandLineError.
bool parseProgramOptions(int argc, const char* const* argv, ProgramOptions& o, std::ostream& out);

/// <stem>.csv etc.: o.output, or the input's stem + ".program".
std::string programOutputStem(const ProgramOptions& o);

}  // namespace haptictwin::app
