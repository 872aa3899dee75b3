// Writes a file so that readers see either nothing or the complete file: the content goes to a
// temporary file beside the target, is flushed, then renamed over the target.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace haptictwin {

/// Calls `write` with a stream on a temporary file in the target's directory, then renames it to
/// `path`. On any failure (cannot create, write error, `write` throws) the temporary file is
/// removed, `path` is left as it was, and std::runtime_error names the path and the cause.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace haptictwin
