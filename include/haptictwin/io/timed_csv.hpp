// Timed input series for batch jobs: wrench logs (time and the 6 wrench components measured at F
// in H) and Cartesian target paths (time and a pose of E in R). Strict readers: the header must be
// exactly the expected columns, every value a finite number, time non-negative and strictly
// increasing; every error names file:line and the column. Formats and bounds in docs/batch.md and
// docs/limits.md.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

struct TimedRow {
  double time_s = 0.0;
  std::array<double, 6> values{};
  std::uint64_t line = 0;  ///< line in the file (1: header); blank lines are not bounded
};

/// time_s, f_F_H_x, f_F_H_y, f_F_H_z (N), m_F_H_x, m_F_H_y, m_F_H_z (N m)
const std::vector<std::string>& wrenchLogColumns();
/// time_s, x, y, z (m), roll, pitch, yaw (rad; URDF convention): the pose of E in R.
const std::vector<std::string>& posePathColumns();

/// Longest line of a timed CSV (bytes, without the line break): 7 shortest round-trip numbers
/// take at most 7 x 24 bytes, so this leaves room for padding and is still one small buffer.
inline constexpr std::size_t kMaxTimedCsvLineBytes = 4096;
/// Most data rows of a timed CSV: a row costs sizeof(TimedRow) = 64 bytes held in memory, so at
/// most 256 MB (about 66 min of a 1 kHz log). Longer logs are split into several jobs.
inline constexpr std::size_t kMaxTimedCsvRows = 4'000'000;

/// Reads a CSV with exactly `columns` (time_s first, then 6 values) from `in`; `source` names it
/// in messages. A UTF-8 byte-order mark, "\r\n" line ends and blank lines are accepted. Throws
/// std::runtime_error "source:line: ..." on any problem (input echoed by quoteInput): wrong
/// header, field count, a value that is not a finite number, a negative, repeated or decreasing
/// time, a NUL byte, a line or a row count above the bounds above. Nothing is returned half-read.
/// `max_rows` lowers the row bound (tests; the fuzz targets keep memory small).
std::vector<TimedRow> readTimedCsv(std::istream& in, const std::string& source,
                                   const std::vector<std::string>& columns,
                                   std::size_t max_rows = kMaxTimedCsvRows);

/// Opens `path` (refusing a directory or a non-regular file, naming it) and reads it as above.
std::vector<TimedRow> readTimedCsv(const std::string& path,
                                   const std::vector<std::string>& columns);

/// Writes a wrench log to `out` (shortest round-trip numbers, so a replay is bit-exact).
void writeWrenchLogCsv(std::ostream& out, const std::vector<TimedRow>& rows);
/// The same, atomically to `path` (writeFileAtomically).
void writeWrenchLogCsv(const std::string& path, const std::vector<TimedRow>& rows);

}  // namespace haptictwin
