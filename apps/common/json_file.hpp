// A JSON file that haptictwin-batch reads back (a shard's report, a job's sidecar), read through
// a byte bound so that a huge or endless file is refused rather than exhausting memory.
#pragma once

#include <cstddef>
#include <string>

#include "haptictwin/io/json.hpp"

namespace haptictwin::app {

/// Reads `path` (a regular file of at most `max_bytes` bytes) as JSON. Throws std::runtime_error
/// "path: ..." naming what it was expected to be (`what`, "a batch report") when it cannot be
/// opened, is larger, or is not valid JSON (with the parser's byte position).
Json readJsonFile(const std::string& path, std::size_t max_bytes, const std::string& what);

}  // namespace haptictwin::app
