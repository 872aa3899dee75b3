// libFuzzer target: the batch manifest parser (app::readManifest) on arbitrary bytes, through an
// in-memory file. A std::runtime_error with a clean message is a pass; a crash, hang, other
// exception, bad message, or a returned job that checkJob() refuses is a finding.
// It explores the parser, not the file system: a job bound of kFuzzMaxJobs, and inputs whose
// sweep globs name another directory are skipped (a glob in the working directory lists one
// directory; libFuzzer's corpus paths are relative to it, so it is not changed).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "fuzz_support.hpp"

namespace {

void checkJobs(const std::vector<haptictwin::app::BatchJob>& jobs) {
  if (jobs.empty()) haptictwin::fuzz::finding("readManifest returned no job without an error");
  for (const haptictwin::app::BatchJob& job : jobs) {
    try {
      haptictwin::app::checkJob(job);
    } catch (const std::exception& e) {
      haptictwin::fuzz::finding(std::string("readManifest returned a refused job: ") + e.what());
    }
  }
}

// A manifest of this many jobs exercises every bound check; the real bound's (100,000) are
// tested in test_batch_sweep without expanding, and would cost a second per input here.
constexpr std::size_t kFuzzMaxJobs = 1000;

// True when a line is a `vary input` or `vary urdf` line with a '/' in it: a glob such as
// /*/*/*/* would walk the machine's file system (slow, and not the parser's behaviour).
bool globsElsewhere(const std::uint8_t* data, std::size_t size) {
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string vary, key;
    words >> vary >> key;
    const bool path_key = key.rfind("input", 0) == 0 || key.rfind("urdf", 0) == 0;
    if (vary == "vary" && path_key && line.find('/') != std::string::npos) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (globsElsewhere(data, size)) return 0;
  const std::string& path = haptictwin::fuzz::writeInputFile(data, size);
  try {
    std::ifstream in(path, std::ios::binary);
    checkJobs(haptictwin::app::readManifest(in, path, kFuzzMaxJobs));
  } catch (const std::runtime_error& e) {
    haptictwin::fuzz::checkMessage(e.what());
  }
  return 0;
}
