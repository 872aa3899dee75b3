#include "run_outputs.hpp"

#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/trajectory_csv.hpp"

namespace haptictwin::app {

RunOutputs stageRunOutputs(const RunOutputPaths& paths, const InputIndex& inputs,
                           std::ostream& log) {
  std::vector<std::string> outputs = {paths.trajectory, paths.summary};
  if (!paths.wrench_log.empty()) outputs.push_back(paths.wrench_log);
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (const std::string& gone : removeDeadPartials(outputs[i])) {
      log << "haptictwin-run: removed " << gone
          << ", left by a process that is no longer running\n";
    }
    checkOutputTarget(outputs[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (normalisedOutputPath(outputs[i]) == normalisedOutputPath(outputs[j])) {
        throw std::invalid_argument(shownPath(outputs[i]) + " and " + shownPath(outputs[j]) +
                                    " are the same file: -o, --summary and --wrench-log need "
                                    "different paths");
      }
    }
    if (const InputIndex::Input* in = inputs.find(outputs[i])) {
      throw std::invalid_argument(shownPath(outputs[i]) + " is the " + in->role + " (" + in->where +
                                  " " + shownPath(in->path) +
                                  "): writing it would destroy that input; choose another output");
    }
  }
  for (const std::string& output : outputs) createOutputDirectory(output);  // all checks passed
  RunOutputs files;
  files.trajectory = std::make_unique<StagedFile>(paths.trajectory);
  files.summary = std::make_unique<StagedFile>(paths.summary);
  if (!paths.wrench_log.empty()) files.wrench_log = std::make_unique<StagedFile>(paths.wrench_log);
  return files;
}

void publishRunOutputs(RunOutputs& files, const TrajectoryRecorder& trajectory,
                       const SessionSummary& summary, const std::vector<TimedRow>& wrench_log) {
  writeTrajectoryCsv(files.trajectory->stream(), trajectory);
  summary.printJson(files.summary->stream());
  std::vector<StagedFile*> data = {files.trajectory.get()};
  if (files.wrench_log) {
    writeWrenchLogCsv(files.wrench_log->stream(), wrench_log);
    data.push_back(files.wrench_log.get());
  }
  publishWithMarkerLast(data, *files.summary);
}

}  // namespace haptictwin::app
