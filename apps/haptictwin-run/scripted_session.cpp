#include "scripted_session.hpp"

#include <stdexcept>
#include <string>

#include "app_options.hpp"

namespace haptictwin::app {

ScriptedSessionRecording makeScriptedSessionRecording(const RobotModel& model,
                                                      const ScriptedSessionSettings& settings) {
  ScriptedSessionRecording recording;
  try {
    recording.trajectory = std::make_unique<TrajectoryRecorder>(
        model, settings.steps / static_cast<std::size_t>(settings.record_every) + 2, false,
        settings.contact);
    if (settings.log_wrench) {
      checkRecordingSize(settings.steps, sizeof(TimedRow) / sizeof(double), "the wrench log");
    }
  } catch (const std::invalid_argument& e) {
    const std::string bound = "--duration " + shortestText(settings.duration_s) + " s at --dt " +
                              shortestText(settings.dt_s) + " s, --record-every " +
                              std::to_string(settings.record_every);
    throw std::invalid_argument(bound + ": " + e.what() +
                                " (a larger --record-every records less)");
  }
  return recording;
}

void runScriptedSession(Twin& twin, const ScriptedWrench& script,
                        const ScriptedSessionSettings& settings, SessionLoop& loop,
                        ScriptedSessionRecording& recording) {
  TrajectoryRecorder& trajectory = *recording.trajectory;
  trajectory.record(twin, Vector6d::Zero());  // the initial state, t = 0
  if (settings.log_wrench) recording.wrench_log.reserve(settings.steps);
  const double dt_s = settings.dt_s;
  const std::size_t every = settings.record_every;
  Vector6d wrench_F_H = Vector6d::Zero();
  loop.run(
      settings.steps, dt_s,
      [&](std::size_t k) {
        const double t = static_cast<double>(k) * dt_s;
        wrench_F_H = script.calcWrench_F_H(t);
        if (settings.log_wrench) {
          TimedRow row;
          row.time_s = t;
          for (int i = 0; i < 6; ++i) row.values[static_cast<std::size_t>(i)] = wrench_F_H[i];
          recording.wrench_log.push_back(row);  // reserved: no allocation
        }
        twin.step(dt_s, wrench_F_H);
        return t;
      },
      [&](std::size_t k) {
        if ((k + 1) % every == 0) trajectory.record(twin, wrench_F_H);
      });
}

}  // namespace haptictwin::app
