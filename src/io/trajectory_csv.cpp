#include "haptictwin/io/trajectory_csv.hpp"

#include <cmath>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/number_text.hpp"

namespace haptictwin {

void writeTrajectoryCsvHeader(std::ostream& out, const TrajectoryRecorder& recorder) {
  const auto& cols = recorder.getColumnNames();
  for (size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
  out << '\n';
}

void writeTrajectoryCsv(std::ostream& out, const TrajectoryRecorder& recorder) {
  writeTrajectoryCsvHeader(out, recorder);
  writeTrajectoryCsvRows(out, recorder);
}

void writeTrajectoryCsvRows(std::ostream& out, const TrajectoryRecorder& recorder) {
  // The rows are formatted into one block and handed to the stream a block at a time: the
  // stream's per-call cost (a sentry per cell and separator) was a third of the formatting.
  constexpr std::size_t kBlockBytes = std::size_t{1} << 16;
  constexpr std::size_t kMaxCellBytes = kMaxCsvNumberChars + 1;  // the number and ',' or '\n'
  char block[kBlockBytes];
  char* const end = block + kBlockBytes;
  char* p = block;
  const int cols = recorder.getNumColumns();
  for (std::size_t r = 0; r < recorder.getNumRows(); ++r) {
    for (int c = 0; c < cols; ++c) {
      if (static_cast<std::size_t>(end - p) < kMaxCellBytes) {
        out.write(block, p - block);
        p = block;
      }
      // Shortest form that reads back to the same double: replays are bit-exact.
      p = csvNumber(p, end, recorder.get(r, c));
      *p++ = c + 1 < cols ? ',' : '\n';
    }
  }
  out.write(block, p - block);
}

void writeTrajectoryCsvFile(const std::string& path, const TrajectoryRecorder& recorder) {
  writeFileAtomically(path, [&](std::ostream& out) { writeTrajectoryCsv(out, recorder); });
}

}  // namespace haptictwin
