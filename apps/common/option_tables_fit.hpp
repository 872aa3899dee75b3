// The haptic robot's model and its IK settings as options: haptictwin-fit and the node's
// reachability check (docs/fit.md) take them from these tables.
#pragma once

#include "haptictwin/fit/haptic_robot_ik.hpp"
#include "haptictwin/model/haptic_robot_model.hpp"
#include "option_table.hpp"

namespace haptictwin::app {

/// --haptic-robot, --haptic-robot-base-link, --haptic-robot-flange-link.
const OptionTable<HapticRobotSpec>& hapticRobotSpecTable();

/// loadHapticRobotModel(spec) for a spec these options gave: a ModelError (no such file, link or
/// model) is rethrown prefixed "--haptic-robot: ", so that the tool's error names the option.
RobotModel loadHapticRobotOption(const HapticRobotSpec& spec);

/// --ik-tolerance, --ik-joint-margin, --ik-max-condition, --ik-starts, --ik-max-iterations.
const OptionTable<IkSettings>& ikSettingsTable();

}  // namespace haptictwin::app
