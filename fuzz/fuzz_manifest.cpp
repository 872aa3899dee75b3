// libFuzzer target: the batch manifest parser (app::readManifest) on arbitrary bytes, through an
// in-memory file. A std::runtime_error with a clean message is a pass; a crash, hang, other
// exception, bad message, or a returned job that checkJob() refuses is a finding.
#include <cstddef>
#include <cstdint>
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = haptictwin::fuzz::writeInputFile(data, size);
  try {
    checkJobs(haptictwin::app::readManifest(path));
  } catch (const std::runtime_error& e) {
    haptictwin::fuzz::checkMessage(e.what());
  }
  return 0;
}
