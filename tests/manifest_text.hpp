// A batch manifest read from text, named "jobs.ini" in messages (test_batch_manifest,
// test_batch_sweep): its jobs, or the message that refused it.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "batch_manifest.hpp"

namespace haptictwin::test {

inline std::vector<app::BatchJob> readManifestText(const std::string& text,
                                                   std::size_t max_jobs = app::kMaxManifestJobs) {
  std::istringstream in(text);
  return app::readManifest(in, "jobs.ini", max_jobs);
}

/// The message that refused `text`, or "" when it was read.
inline std::string manifestError(const std::string& text,
                                 std::size_t max_jobs = app::kMaxManifestJobs) {
  try {
    readManifestText(text, max_jobs);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace haptictwin::test
