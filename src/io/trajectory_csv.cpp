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
  CsvBlockWriter rows(out);
  writeTrajectoryCsvRows(rows, recorder);
  rows.flush();
}

void writeTrajectoryCsvRows(CsvBlockWriter& out, const TrajectoryRecorder& recorder) {
  const int cols = recorder.getNumColumns();
  for (std::size_t r = 0; r < recorder.getNumRows(); ++r) {
    for (int c = 0; c < cols; ++c) out.cell(recorder.get(r, c), c + 1 == cols);
  }
}

void writeTrajectoryCsvFile(const std::string& path, const TrajectoryRecorder& recorder) {
  writeFileAtomically(path, [&](std::ostream& out) { writeTrajectoryCsv(out, recorder); });
}

}  // namespace haptictwin
