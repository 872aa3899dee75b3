#include "haptictwin/io/trajectory_csv.hpp"

#include <charconv>
#include <cmath>

#include "haptictwin/io/atomic_file.hpp"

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
  char buf[64];
  for (std::size_t r = 0; r < recorder.getNumRows(); ++r) {
    for (int c = 0; c < recorder.getNumColumns(); ++c) {
      if (c) out << ',';
      // Shortest form that reads back to the same double: replays are bit-exact.
      const auto res = std::to_chars(buf, buf + sizeof(buf), recorder.get(r, c));
      out.write(buf, res.ptr - buf);
    }
    out << '\n';
  }
}

void writeTrajectoryCsvFile(const std::string& path, const TrajectoryRecorder& recorder) {
  writeFileAtomically(path, [&](std::ostream& out) { writeTrajectoryCsv(out, recorder); });
}

}  // namespace haptictwin
