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
#include <stdexcept>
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

/// "a wrench log" for wrenchLogColumns(), "a target path" for posePathColumns(), else "".
std::string timedCsvKindName(const std::vector<std::string>& columns);

/// A timed CSV whose header is exactly that of the other kind (a target path read as a wrench
/// log, or the reverse). what() is problem() and ": read it as <the kind found>"; an app names
/// its own option instead (haptictwin-batch: --kind, kind =).
class TimedCsvKindError : public std::runtime_error {
 public:
  TimedCsvKindError(const std::string& problem, const std::vector<std::string>& found)
      : std::runtime_error(problem + ": read it as " + timedCsvKindName(found)),
        problem_(problem),
        found_(found) {}
  /// "path.csv:1: this is a target path (time_s,x,...), read as a wrench log", without a fix.
  const std::string& problem() const { return problem_; }
  /// The columns of the kind the header is: posePathColumns() or wrenchLogColumns().
  const std::vector<std::string>& found() const { return found_; }

 private:
  std::string problem_;
  std::vector<std::string> found_;
};

/// Longest line of a timed CSV (bytes, without the line break): 7 shortest round-trip numbers
/// take at most 7 x 24 bytes, so this leaves room for padding and is still one small buffer.
inline constexpr std::size_t kMaxTimedCsvLineBytes = 4096;
/// Most data rows of a timed CSV: a row costs sizeof(TimedRow) = 64 bytes held in memory, so at
/// most 256 MB (about 66 min of a 1 kHz log). Longer logs are split into several jobs.
inline constexpr std::size_t kMaxTimedCsvRows = 4'000'000;

/// Reads a CSV with exactly `columns` (time_s first, then 6 values) from `in`; `source` names it
/// in messages. A UTF-8 byte-order mark, "\r\n" line ends and blank lines are accepted. Throws
/// std::runtime_error "source:line: ..." on any problem (input echoed by quoteInput): wrong
/// header (TimedCsvKindError when it is the other kind's), field count, a value that is not a
/// finite number, a negative, repeated or decreasing time, a NUL byte, a line or a row count above
/// the bounds above. Nothing is returned half-read. `max_rows` lowers the row bound (tests; the
/// fuzz targets keep memory small).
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
