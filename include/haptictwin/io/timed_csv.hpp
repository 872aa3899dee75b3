// Timed input series for batch jobs: wrench logs (time and the 6 wrench components measured at F
// in H) and Cartesian target paths (time and a pose of E in R). Strict readers: the header must be
// exactly the expected columns, every value a finite number, time strictly increasing; every
// error names file:line and the column. Formats in docs/batch.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "haptictwin/types.hpp"

namespace haptictwin {

struct TimedRow {
  double time_s = 0.0;
  std::array<double, 6> values{};
  int line = 0;  ///< line in the file (1: header)
};

/// time_s, f_F_H_x, f_F_H_y, f_F_H_z (N), m_F_H_x, m_F_H_y, m_F_H_z (N m)
const std::vector<std::string>& wrenchLogColumns();
/// time_s, x, y, z (m), roll, pitch, yaw (rad; URDF convention): the pose of E in R.
const std::vector<std::string>& posePathColumns();

/// Reads a CSV with exactly `columns` (time_s first, then 6 values). Throws std::runtime_error
/// "file:line: ..." on any problem; nothing is returned half-read.
std::vector<TimedRow> readTimedCsv(const std::string& path,
                                   const std::vector<std::string>& columns);

/// Writes a wrench log atomically (shortest round-trip numbers, so a replay is bit-exact).
void writeWrenchLogCsv(const std::string& path, const std::vector<TimedRow>& rows);

}  // namespace haptictwin
