// Why an input path (a URDF, a CSV, a manifest, a --config file) cannot be read, in words that
// say what the path is: a missing file, a dangling symbolic link, a directory, a FIFO or device
// (which would block or read as empty), or errno's reason when the open fails.
#pragma once

#include <string>

namespace haptictwin {

/// "" when `path` is a regular file (or a symbolic link to one); otherwise a phrase that follows
/// "path: " in a message: "no such file", "is a symbolic link to 'x', which does not exist",
/// "is a directory, not a file", "is a FIFO (named pipe), not a regular file (write it to a
/// file first)", or "cannot open it: <errno's reason>" when the path cannot be examined
/// ("Not a directory", "Permission denied" on a directory on the way). A regular file may still
/// fail to open (permission): then openFailure().
std::string inputFileProblem(const std::string& path);

/// "cannot open it: <strerror(err)>", for an open(2) that failed with `err`.
std::string openFailure(int err);

}  // namespace haptictwin
