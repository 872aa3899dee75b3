// The report of one haptictwin-batch run (--report FILE, docs/batch.md "Reports, merging and
// resuming"): what the run was (the manifest, its expansion, the shard) and one result per job of
// the shard. Written here, read back here (--merge-reports), so its format is defined once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/json.hpp"

namespace haptictwin::app {

inline constexpr const char* kReportFormat = "haptictwin-batch-report";
inline constexpr const char* kMergedReportFormat = "haptictwin-batch-merged-report";
inline constexpr int kReportVersion = 1;
/// Largest report read (bytes): one of kMaxManifestJobs (100,000) jobs is about 40 MB. Parsed,
/// a byte costs up to ~17 bytes (measured: 16 MiB of [0,0,...] peaked at 272 MB), so 64 MiB
/// bounds a hostile report to ~1.1 GB.
inline constexpr std::size_t kMaxReportBytes = std::size_t{64} << 20;

/// One job's line of a report.
struct ReportResult {
  std::size_t index = 0;  ///< the job's position in the expanded manifest
  std::string name, defined_at;
  std::string status;  ///< "ok", "failed" or "done" (skipped by --skip-done)
  std::string error;   ///< failed only
  std::uint64_t steps = 0, refused_steps = 0;
  double simulated_s = 0.0, wall_s = 0.0;  ///< s
  std::string limits_hit;
  std::vector<std::string> outputs;
  std::string output_sha256;
};

struct ShardReport {
  std::string manifest;         ///< the path as given ("" for a job from flags)
  std::string manifest_sha256;  ///< of the manifest's bytes ("" for a job from flags)
  std::string jobs_sha256;      ///< jobsDigest() of the expanded job list
  std::size_t jobs = 0;         ///< every job of the expansion, all shards
  unsigned shard_index = 0, shard_count = 1;
  unsigned threads = 1;
  bool skip_done = false;
  double wall_s = 0.0;  ///< the run's wall time (s)
  std::vector<ReportResult> results;
};

/// sha256 of a canonical text of `jobs` (each job's index, name, output and sorted settings,
/// every field length-prefixed): ties a report to one expansion of one manifest, since globs
/// depend on the file system.
std::string jobsDigest(const std::vector<BatchJob>& jobs);

/// The report's header for a run of `jobs` from `manifest` ("" when from flags).
ShardReport reportHeader(const std::string& manifest, const std::vector<BatchJob>& jobs);

/// Job `index`'s line for `result`.
ReportResult reportResult(std::size_t index, const BatchJob& job, const JobResult& result);

Json toJson(const ReportResult& r);
Json toJson(const ShardReport& r);

/// Writes `report` (a shard's or a merged one) to the staged file and publishes it: staged before
/// the jobs ran or the merge, so that an unwritable path fails first; a reader never sees half.
void publishReport(StagedFile& file, const Json& report);

/// Reads and checks a report written by --report: every field's presence, type and range (the
/// version, a known status, indices below `jobs` and of the report's shard, at most
/// kMaxManifestJobs results, no job twice). Throws std::runtime_error "path: ..." naming the
/// field ("results[3].status") for anything else, and for a file that is not a shard's report.
ShardReport readShardReport(const std::string& path);

}  // namespace haptictwin::app
