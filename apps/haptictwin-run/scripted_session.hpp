// haptictwin-run's session: the twin under a scripted operator wrench, through the apps'
// session loop, recorded in memory (bounded) until it is published.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"
#include "haptictwin/sim/scripted_wrench.hpp"
#include "haptictwin/twin.hpp"
#include "session_loop.hpp"

namespace haptictwin::app {

struct ScriptedSessionSettings {
  double duration_s = 0.0, dt_s = 0.0;  ///< --duration, --dt (s)
  std::size_t steps = 0;                ///< countSteps(duration_s, dt_s)
  unsigned record_every = 1;            ///< --record-every
  bool log_wrench = false;              ///< --wrench-log given
  bool contact = false;                 ///< the twin has a ContactModel: the contact columns
};

/// What the session records: every record_every-th state, and the wrench of every step (the
/// wrench log, when asked for).
struct ScriptedSessionRecording {
  std::unique_ptr<TrajectoryRecorder> trajectory;
  std::vector<TimedRow> wrench_log;  ///< reserved for every step: recording it never allocates
};

/// Allocates the recording for the whole session. Throws std::invalid_argument beyond
/// kMaxRecordingBytes, naming --duration, --dt and --record-every.
ScriptedSessionRecording makeScriptedSessionRecording(const RobotModel& model,
                                                      const ScriptedSessionSettings& settings);

/// Records the initial state, then runs the session's steps under `script` through `loop`.
void runScriptedSession(Twin& twin, const ScriptedWrench& script,
                        const ScriptedSessionSettings& settings, SessionLoop& loop,
                        ScriptedSessionRecording& recording);

}  // namespace haptictwin::app
