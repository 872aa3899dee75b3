// The tables haptictwin-batch prints on stdout (docs/batch.md): the one job table of a run and of
// a merge (--merge-reports), and the job list of --list.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "batch_job.hpp"

namespace haptictwin::app {

/// One row of the job table.
struct TableRow {
  std::string name;    ///< shown escaped (shownInput), cut to the column
  std::string status;  ///< "ok", "FAILED", "done"; a merge's "unreported", "absent", "mismatch"
  /// steps, simulated s and wall s; none for a job no report describes (shown as "-").
  std::optional<std::uint64_t> steps;
  double simulated_s = 0.0, wall_s = 0.0;
  std::string detail;  ///< the limits hit, or the error / reason
};

/// A run's row for `result` (status "ok", "FAILED" or "done").
TableRow tableRow(const BatchJob& job, const JobResult& result);

/// The header line, then one line per row: job, status, steps, sim s, wall s, limits hit / error.
/// The status column is 8 wide, wider when a status needs it.
void printJobTable(std::ostream& out, const std::vector<TableRow>& rows);

/// --list: the header "index\tname\toutput\tdefined_at", then one tab-separated line per job of
/// `which`, names and paths shown escaped when they hold control or non-ASCII bytes.
void printJobList(std::ostream& out, const std::vector<BatchJob>& jobs,
                  const std::vector<std::size_t>& which);

}  // namespace haptictwin::app
