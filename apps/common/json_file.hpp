// A JSON file that haptictwin-batch reads back (a shard's report, a job's sidecar), read through
// a byte bound so that a huge or endless file is refused rather than exhausting memory.
#pragma once

#include <cstddef>
#include <string>

#include "haptictwin/io/json.hpp"

namespace haptictwin::app {

/// The deepest nesting of arrays and objects read. The formats read are at most 4 deep (a report's
/// results[].outputs[]; a sidecar's summary); 16 leaves room to grow and bounds the parser's
/// per-level nodes and recursion.
inline constexpr std::size_t kMaxJsonDepth = 16;

/// The most members of one object read. A sidecar's settings (every job key set) is the largest
/// object, under 100; Json (ordered_json) inserts a member in linear time, so this bounds the
/// parse to at most 256 comparisons per member.
inline constexpr std::size_t kMaxJsonObjectMembers = 256;

/// Reads `path` (a regular file of at most `max_bytes` bytes) as JSON. Throws std::runtime_error
/// "path: ..." naming what it was expected to be (`what`, "a batch report") when it cannot be
/// opened, is larger, nests deeper than kMaxJsonDepth ("path:LINE: byte N: nested deeper...") or
/// has an object of more than kMaxJsonObjectMembers,
/// is not valid JSON (with the parser's byte position), or exhausts memory.
Json readJsonFile(const std::string& path, std::size_t max_bytes, const std::string& what);

}  // namespace haptictwin::app
