// The two inputs of a batch job (docs/batch.md, "Inputs"), each run through the session loop
// and recorded: a wrench log replayed into the twin, or a target path that the simulated
// operator follows through the simulated haptic robot.
#pragma once

#include <cstddef>
#include <vector>

#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/wrench_log_replay.hpp"
#include "haptictwin/sim/simulated_haptic_robot.hpp"
#include "haptictwin/sim/simulated_operator.hpp"
#include "haptictwin/twin.hpp"
#include "job_recording.hpp"
#include "session_loop.hpp"

namespace haptictwin::app {

/// Records the initial state, then runs `steps` steps of dt_s (s), each under the log's wrench
/// for the step (WrenchLogReplay), and records each.
void replayWrenchLog(Twin& twin, const std::vector<TimedRow>& log,
                     WrenchLogInterpolation interpolation, double dt_s, std::size_t steps,
                     SessionLoop& loop, JobRecording& recording);

/// Records the initial state, then runs `steps` closed-loop cycles of dt_s (s) in which the
/// simulated operator (`hand`) follows the path's poses of E in R (time_s, x,y,z (m),
/// roll,pitch,yaw (rad)) through the simulated haptic robot (`robot`); records each with the
/// measured wrench and the robot's flange pose.
void followTargetPath(Twin& twin, const std::vector<TimedRow>& path, const OperatorParameters& hand,
                      const HapticRobotParameters& robot, double dt_s, std::size_t steps,
                      SessionLoop& loop, JobRecording& recording);

}  // namespace haptictwin::app
