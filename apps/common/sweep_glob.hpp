// The file globs of a sweep's `vary input` and `vary urdf` items (docs/batch.md, "Sweeps"):
// glob(3) patterns, relative to the working directory like every path of a manifest.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace haptictwin::app {

/// True when `item` has a '*', '?' or '[': it is a pattern, not a path.
bool isGlobPattern(const std::string& item);

/// The regular files (after following links) that `pattern` matches, sorted bytewise. Throws
/// std::runtime_error "<where>: ..." naming the pattern when it matches none, or more than
/// `max_matches`.
std::vector<std::string> globRegularFiles(const std::string& pattern, const std::string& where,
                                          std::size_t max_matches);

}  // namespace haptictwin::app
