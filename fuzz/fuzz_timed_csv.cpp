// libFuzzer target: the timed CSV reader (readTimedCsv) on arbitrary bytes, with both column sets
// (wrench log, pose path). The reader takes a path, so the input goes through an in-memory file.
// A std::runtime_error with a clean message is a pass; a crash, hang, other exception (bad_alloc,
// length_error, invalid_argument), bad message, or rows that break the reader's promises (finite,
// time strictly increasing, line numbers in order) are findings.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "haptictwin/io/timed_csv.hpp"

namespace {

using haptictwin::TimedRow;
using haptictwin::fuzz::finding;

void checkRows(const std::vector<TimedRow>& rows) {
  if (rows.empty()) finding("readTimedCsv returned no rows without an error");
  std::uint64_t previous_line = 1;  // the header
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const TimedRow& r = rows[k];
    if (!std::isfinite(r.time_s)) finding("non-finite time at line " + std::to_string(r.line));
    for (const double v : r.values) {
      if (!std::isfinite(v)) finding("non-finite value at line " + std::to_string(r.line));
    }
    if (k > 0 && !(r.time_s > rows[k - 1].time_s)) {
      finding("time not strictly increasing at line " + std::to_string(r.line));
    }
    if (r.line <= previous_line) finding("line numbers out of order: " + std::to_string(r.line));
    previous_line = r.line;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = haptictwin::fuzz::writeInputFile(data, size);
  for (const auto* columns : {&haptictwin::wrenchLogColumns(), &haptictwin::posePathColumns()}) {
    try {
      checkRows(haptictwin::readTimedCsv(path, *columns));
    } catch (const std::runtime_error& e) {
      haptictwin::fuzz::checkMessage(e.what());
    }
  }
  return 0;
}
