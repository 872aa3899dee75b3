// haptictwin-batch's run (docs/batch.md): the jobs of a shard run on threads with progress, then
// the job table, the report (staged before any job runs, published after) and each job's notes
// and failure. The command line is parsed by the app; --merge-reports is mergeCommand.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "option_ranges.hpp"

namespace haptictwin::app {

struct BatchRun {
  std::string manifest;        ///< the manifest read ("" for a job from flags)
  std::vector<BatchJob> jobs;  ///< every job of the manifest (or the one from flags)
  Shard shard;                 ///< which of them run (index/count)
  unsigned threads = 1;        ///< worker threads, 1 to kMaxThreads
  std::string report;          ///< --report FILE, "" for none
  bool skip_done = false;      ///< --skip-done
  bool progress_bar = false;   ///< a bar redrawn on `err` (a terminal), else one line per job
};

/// Runs `run`'s shard: progress and notes on `err`, the table and "N of M jobs ok ..." on `out`.
/// Returns 0 when every job ran ok and the report (if any) was published, 1 otherwise; throws
/// for bad input found before any job runs (an output refused, an unwritable --report: exit 2).
int runBatchCommand(const BatchRun& run, std::ostream& out, std::ostream& err);

}  // namespace haptictwin::app
