// The haptic robot's model and its IK settings as options: haptictwin-fit and the node's
// reachability check (docs/fit.md) take them from these tables.
#pragma once

#include "haptictwin/fit/haptic_robot_ik.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

/// --haptic-robot, --haptic-robot-base-link, --haptic-robot-flange-link.
const OptionTable<HapticRobotSpec>& hapticRobotSpecTable();

/// loadHapticRobotModel(spec) for a spec these options gave: a ModelError is rethrown prefixed
/// with the option to fix: "--haptic-robot: " (no such file or model), else the links' options
/// with their values (a link the model lacks).
RobotModel loadHapticRobotOption(const HapticRobotSpec& spec);

/// --ik-tolerance, --ik-joint-margin, --ik-max-condition, --ik-starts, --ik-max-iterations.
const OptionTable<IkSettings>& ikSettingsTable();

}  // namespace haptictwin::app
