// haptictwin-run's outputs: checked and staged before the session, so that a bad path fails at
// once; published only when the session is complete and right.
#pragma once

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "batch_outputs.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/io/timed_csv.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"

namespace haptictwin::app {

struct RunOutputPaths {
  std::string trajectory;  ///< -o
  std::string summary;     ///< --summary
  std::string wrench_log;  ///< --wrench-log; empty: none
};

/// The staged files, created and held open from before the session: an fd shortage during the
/// session (e.g. clients of the browser view) cannot lose them.
struct RunOutputs {
  std::unique_ptr<StagedFile> trajectory, summary, wrench_log;  ///< wrench_log null when none
};

/// Checks every output (a refused target, two outputs on the same file, an output that is one
/// of `inputs`; throws std::invalid_argument naming the paths and the options), creates their
/// missing directories (createOutputDirectory) and stages them.
/// Leftovers of dead processes are removed and reported on `log`.
RunOutputs stageRunOutputs(const RunOutputPaths& paths, const InputIndex& inputs,
                           std::ostream& log);

/// Writes the trajectory, the summary (JSON) and the wrench log, and publishes them, the summary
/// last (the completion marker).
void publishRunOutputs(RunOutputs& files, const TrajectoryRecorder& trajectory,
                       const SessionSummary& summary, const std::vector<TimedRow>& wrench_log);

}  // namespace haptictwin::app
