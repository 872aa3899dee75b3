// Writes files so that readers see either nothing or the complete file: the content goes to a
// staging file beside the target (".<name>.haptictwin-partial-<pid>-<n>"), is flushed and
// fsynced, then renamed over the target. Targets that exist and are not regular files (a symbolic
// link, a FIFO, a device, a directory) are refused, never replaced. Several files that belong
// together are published in an order that a reader can check (docs/batch.md, "Outputs").
#pragma once

#include <fstream>  // includers rely on it
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace haptictwin {

/// Throws std::runtime_error "<path>: ... is a FIFO ..." when `path` exists and is not a regular
/// file (checked with lstat: a symbolic link is refused, not followed). Absent is fine.
void checkOutputTarget(const std::string& path);

/// Removes the staging files of `path` left by processes that are no longer running (a kill -9
/// or a crash); returns the names removed. Staging files of running processes are left alone.
std::vector<std::string> removeDeadPartials(const std::string& path);

/// One output being written: created (after checkOutputTarget) as a staging file, published by
/// rename. Destroying it unpublished removes the staging file, so a failure never touches
/// `path`.
class StagedFile {
 public:
  /// Throws std::runtime_error naming `path` when the target is refused or the staging file
  /// cannot be created (missing directory, no permission).
  explicit StagedFile(std::string path);
  ~StagedFile();
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  std::ostream& stream() { return out_; }
  /// Flushes, checks for write errors, fsyncs and closes. Throws naming `path`.
  void finish();
  /// Renames the finished staging file onto `path` (checking the target again, and that the
  /// staging name is still the file this object created and wrote). Throws.
  void publish();

  const std::string& getPath() const { return path_; }
  const std::string& getStagingPath() const { return staging_; }

 private:
  class FdBuffer;  // writes to fd_, the descriptor opened with O_EXCL | O_NOFOLLOW

  std::string path_, staging_;
  int fd_ = -1;
  std::unique_ptr<FdBuffer> buffer_;
  std::ostream out_{nullptr};
  bool finished_ = false, published_ = false;
};

/// Publishes finished files: finishes all and checks every target again (nothing is touched when
/// one is refused), then removes `marker`'s old target, renames each of `data` in order, then
/// `marker` last, so that an old marker never stands beside new data. `after_each` (tests) is
/// called with "" once everything is finished, before the checks, then with each path just
/// published. Throws on the first failure; only a rename failing after the checks leaves data
/// without its marker (recognisably incomplete).
void publishWithMarkerLast(const std::vector<StagedFile*>& data, StagedFile& marker,
                           const std::function<void(const std::string&)>& after_each = {});

/// Calls `write` with a stream on a staging file, then publishes it at `path`. On any failure
/// (refused target, cannot create, write error, `write` throws) the staging file is removed,
/// `path` is left as it was, and std::runtime_error names the path and the cause.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace haptictwin
