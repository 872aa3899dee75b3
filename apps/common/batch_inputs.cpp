#include "batch_inputs.hpp"

#include <utility>

#include "app_options.hpp"
#include "haptictwin/sim/closed_loop.hpp"

namespace haptictwin::app {

void replayWrenchLog(Twin& twin, const std::vector<TimedRow>& log,
                     WrenchLogInterpolation interpolation, double dt_s, std::size_t steps,
                     SessionLoop& loop, JobRecording& recording) {
  recording.record(Vector6d::Zero());
  WrenchLogReplay replay(log, interpolation);
  Vector6d wrench_F_H = Vector6d::Zero();
  loop.run(
      steps, dt_s,
      [&](std::size_t k) {
        const double t = static_cast<double>(k) * dt_s;
        wrench_F_H = replay.at(t);
        twin.step(dt_s, wrench_F_H);
        return t;
      },
      [&](std::size_t) { recording.record(wrench_F_H); });
}

void followTargetPath(Twin& twin, const std::vector<TimedRow>& path, const OperatorParameters& hand,
                      const HapticRobotParameters& robot, double dt_s, std::size_t steps,
                      SessionLoop& loop, JobRecording& recording) {
  recording.record(Vector6d::Zero(), &twin.getX_HF_setpoint());
  const TwinPlacement& placement = twin.getPlacement();
  std::vector<TimedPose> poses;
  for (const TimedRow& row : path) {
    const auto& v = row.values;
    // The target of E in R, as a target of the handle F in H.
    poses.push_back({row.time_s, placement.X_HR * makePose(v[0], v[1], v[2], v[3], v[4], v[5]) *
                                     placement.X_EF});
  }
  SimulatedHapticRobot haptic_robot(robot, dt_s, twin.getX_HF_setpoint());
  const SimulatedOperator op(hand, OperatorTarget::waypoints(std::move(poses)));
  ClosedLoop closed_loop(twin, haptic_robot, op, dt_s);
  loop.run(
      steps, dt_s,
      [&](std::size_t) {
        const double t = twin.getTime();
        closed_loop.step();
        return t;
      },
      [&](std::size_t) {
        recording.record(closed_loop.getMeasuredWrench(), &haptic_robot.getX_HF());
      });
}

}  // namespace haptictwin::app
