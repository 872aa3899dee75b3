// The batch manifest (docs/batch.md): [job name] sections, one job each, and [sweep NAME]
// sections that expand into many (sweep_section.hpp, sweep_expand.hpp), with the [robot NAME]
// sections they vary over; key = value lines in the grammar of key_value_lines.hpp (shared with
// --config files): comments, a '#' after a blank, a path or a name refusing a trailing comment.
// Bounds in docs/limits.md.
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "batch_job.hpp"

namespace haptictwin::app {

/// Most jobs in one manifest (a parsed job holds about 2 KB); split larger runs into manifests.
inline constexpr std::size_t kMaxManifestJobs = 100'000;

/// Reads a manifest from `in`; `source` names it in messages and in each job's `where`. Returns
/// the jobs in file order, each sweep expanded in place (job index = position). Throws
/// std::runtime_error "source:line: ..." for syntax errors, unknown keys, bad values, a key given
/// twice in one job or sweep, two jobs with one name, a job without input or output, a bad sweep
/// or robot section, and input beyond the bounds above (a sweep's size is computed before it is
/// expanded). A UTF-8 byte-order mark and "\r\n" line ends are accepted.
/// `max_jobs` lowers the job bound (tests, fuzzing).
std::vector<BatchJob> readManifest(std::istream& in, const std::string& source,
                                   std::size_t max_jobs = kMaxManifestJobs);

/// Opens `path` (refusing a directory or a non-regular file, naming it) and reads it as above.
std::vector<BatchJob> readManifest(const std::string& path);

}  // namespace haptictwin::app
