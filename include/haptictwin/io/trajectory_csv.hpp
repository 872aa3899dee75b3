// The trajectory CSV (schema in docs/csv-schema.md): one header line of column names, one row
// per recorded step, values in SI units, shortest round-trip decimal form.
#pragma once

#include <ostream>
#include <string>

#include "haptictwin/io/csv_block_writer.hpp"
#include "haptictwin/io/trajectory_recorder.hpp"

namespace haptictwin {

/// Writes the recorded rows as CSV to a stream: the header, then the rows.
void writeTrajectoryCsv(std::ostream& out, const TrajectoryRecorder& recorder);

/// The header line alone, and the rows alone: a streamed recording writes the header once and
/// then each chunk of rows through its own writer (flushed by the caller).
void writeTrajectoryCsvHeader(std::ostream& out, const TrajectoryRecorder& recorder);
void writeTrajectoryCsvRows(CsvBlockWriter& out, const TrajectoryRecorder& recorder);

/// Writes the CSV file atomically (temporary file, then rename). Throws std::runtime_error
/// naming the path when it cannot be written; an existing file is then left untouched.
void writeTrajectoryCsvFile(const std::string& path, const TrajectoryRecorder& recorder);

}  // namespace haptictwin
