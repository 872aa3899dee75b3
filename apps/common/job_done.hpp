// --skip-done (docs/batch.md, "Reports, merging and resuming"): is a job's published result
// already the result this job would write? Decided from its sidecar and the files as they are
// now, without building its model or running it.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "batch_outputs.hpp"

namespace haptictwin::app {

/// The sha256 of files, each read once however many jobs ask (a shared input, a URDF).
class FileHashes {
 public:
  /// Throws std::runtime_error naming the path when it cannot be read.
  const std::string& of(const std::string& path);

 private:
  std::map<std::string, std::string> by_path_;
};

struct DoneCheck {
  bool done = false;
  /// Why the job runs again, when not done: "no sidecar", "its sidecar records d-cart-p = 30,
  /// the manifest 25", "the CSV does not match its sidecar's sha256", ...
  std::string why;
  /// Not done because a file is not there (its sidecar, its CSV, an output it lists): the merge's
  /// "absent", where any other reason is a "mismatch".
  bool absent = false;
  /// The job's output files (jobOutputFiles: its trajectory, its waypoints, its sidecar) that are
  /// not regular files now, in that order, whatever else made it run again: the merge's reason
  /// "its <role> <path> is not there" names the first (absentReason).
  std::vector<JobOutputFile> missing;
  JobResult result;  ///< when done: ok, done, and the figures of its sidecar's summary
};

/// Done when the job's sidecar exists and describes this job: the same settings, every field the
/// job would record now (makeJobSidecar(job, its recorded q0), but job, defined_at and what is
/// checked against files) and the engine of its summary; when it vouches for its CSV (the
/// recorded output_sha256), every other output it lists exists, its waypoints (if any) are the
/// recorded waypoints_sha256's, its input_sha256 is the input's now and its model_sha256 the
/// model's now (a built-in's text, a URDF's file). The recorded fields are compared before any
/// file is hashed. Never throws: a file that cannot be read makes the job run again.
DoneCheck checkJobDone(const BatchJob& job, FileHashes& hashes);

/// "its trajectory out/j3.csv is not there" for the first of `check.missing`, "" when none is.
std::string absentReason(const DoneCheck& check);

/// --skip-done over the jobs `which`: sets results[j] of each done job, writes "note: <where>:
/// re-running: <why>" on `notes` for each other, and returns those (to run), in order.
std::vector<std::size_t> jobsNotDone(const std::vector<BatchJob>& jobs,
                                     const std::vector<std::size_t>& which,
                                     std::vector<JobResult>& results, std::ostream& notes);

}  // namespace haptictwin::app
