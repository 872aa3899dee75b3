// --merge-reports (docs/batch.md, "Reports, merging and resuming"): the reports of a manifest's
// shards merged into one status per job, checked against the outputs as they are now. No job
// runs.
#pragma once

#include <cstddef>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "batch_report.hpp"

namespace haptictwin::app {

/// Most report files read from the directories merged.
inline constexpr std::size_t kMaxReportFiles = 100'000;

struct MergedJob {
  /// "ok", "failed", "unreported" (its shard has no report), "absent" (reported ok or done, but
  /// its CSV, its sidecar or an output is not there) or "mismatch" (its outputs do not describe
  /// it now, as --skip-done decides, or its CSV is not the one the report's output_sha256 names).
  std::string status;
  std::string reason;  ///< why it is not ok ("" when ok)
  bool reported = false;
  ReportResult result;  ///< what its report said, when reported
};

struct MergeResult {
  ShardReport header;  ///< the manifest's now: manifest, its sha256, jobs_sha256, jobs
  unsigned shard_count = 0;
  std::vector<unsigned> reported, missing;    ///< shard indices, ascending
  std::vector<std::string> report_files;      ///< the files read, in order
  std::vector<MergedJob> jobs;                ///< one per job of the manifest, by index
  std::map<std::string, std::size_t> counts;  ///< every status above, 0 included
  bool complete = false;                      ///< every shard reported and every job ok
};

/// The *.json regular files directly in each of `dirs` (sorted; a file named twice is read
/// once). Throws std::runtime_error naming the DIR when it is not a directory or holds more than
/// kMaxReportFiles of them.
std::vector<std::string> reportFilesIn(const std::vector<std::string>& dirs);

/// Merges the reports `files` of the shards of `jobs`, read from `manifest`. Throws
/// std::runtime_error naming the file (and the field) for a file that is not a valid shard
/// report, a report of another manifest or expansion (manifest_sha256, jobs, jobs_sha256), two
/// reports of one shard or reports of different shard counts (naming both), and no report.
MergeResult mergeReports(const std::string& manifest, const std::vector<BatchJob>& jobs,
                         const std::vector<std::string>& files);

/// The merged report (format kMergedReportFormat) of `jobs`.
Json toJson(const MergeResult& merge, const std::vector<BatchJob>& jobs);

/// Prints the job table and "12 of 16 jobs ok; 3 of 4 shards reported (missing: 2)" on `out`;
/// on `err`, each missing shard and each job not ok (where it is defined, its status, why) and
/// the command that re-runs each shard concerned.
void printMerge(const MergeResult& merge, const std::vector<BatchJob>& jobs, std::ostream& out,
                std::ostream& err);

/// haptictwin-batch --manifest M --merge-reports DIR... [--report FILE]: 0 when complete, 1
/// otherwise; throws std::runtime_error for bad input (exit 2), writing nothing.
int mergeCommand(const std::string& manifest, const std::vector<std::string>& dirs,
                 const std::string& report, std::ostream& out, std::ostream& err);

}  // namespace haptictwin::app
