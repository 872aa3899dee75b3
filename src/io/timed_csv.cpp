#include "haptictwin/io/timed_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/csv_block_writer.hpp"
#include "haptictwin/io/csv_cells.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"

namespace haptictwin {
namespace {

static_assert(sizeof(TimedRow) == 64, "docs/limits.md states the memory a row costs");

std::string headerOf(const std::vector<std::string>& columns) {
  std::string h;
  for (const std::string& c : columns) h += (h.empty() ? "" : ",") + c;
  return h;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void checkHeader(const TextLineReader& reader, const std::string& line,
                 const std::vector<std::string>& columns, const std::string& expected) {
  const std::size_t fields = countCsvFields(line);
  const std::vector<std::string> header = splitCsvCells(line, std::min(fields, columns.size() + 1));
  const std::string where = reader.where();
  for (const std::vector<std::string>* other : {&wrenchLogColumns(), &posePathColumns()}) {
    if (*other != columns && header == *other) {
      throw TimedCsvKindError(where + "this is " + timedCsvKindName(*other) + " (" +
                                  headerOf(*other) + "), read as " + timedCsvKindName(columns),
                              *other);
    }
  }
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i >= columns.size()) {
      throw std::runtime_error(where + "unexpected column " + quoteInput(header[i]) +
                               " (expected " + expected + ")");
    }
    if (header[i] != columns[i]) {
      throw std::runtime_error(where + "column " + std::to_string(i + 1) + " is " +
                               quoteInput(header[i]) + ", expected '" + columns[i] +
                               "' (expected " + expected + ")");
    }
  }
  if (header.size() < columns.size()) {
    throw std::runtime_error(where + "missing column '" + columns[header.size()] + "' (expected " +
                             expected + ")");
  }
}

}  // namespace

const std::vector<std::string>& wrenchLogColumns() {
  static const std::vector<std::string> c = {"time_s",  "f_F_H_x", "f_F_H_y", "f_F_H_z",
                                             "m_F_H_x", "m_F_H_y", "m_F_H_z"};
  return c;
}

const std::vector<std::string>& posePathColumns() {
  static const std::vector<std::string> c = {"time_s", "x", "y", "z", "roll", "pitch", "yaw"};
  return c;
}

std::string timedCsvKindName(const std::vector<std::string>& columns) {
  if (columns == wrenchLogColumns()) return "a wrench log";
  if (columns == posePathColumns()) return "a target path";
  return "";
}

std::vector<TimedRow> readTimedCsv(std::istream& in, const std::string& raw_source,
                                   const std::vector<std::string>& columns, std::size_t max_rows) {
  const std::string source = shownPath(raw_source);  // a path may be binary
  TextLineReader reader(in, source, kMaxTimedCsvLineBytes);
  std::string line;
  const std::string expected = headerOf(columns);
  if (!reader.next(line) || isBlankLine(line)) {
    throw std::runtime_error(source + ": empty file (expected the header " + expected + ")");
  }
  checkHeader(reader, line, columns, expected);
  std::vector<TimedRow> rows;
  while (reader.next(line)) {
    if (isBlankLine(line)) continue;
    const std::string where = reader.where();
    const std::size_t fields = countCsvFields(line);
    if (fields != columns.size()) {
      throw std::runtime_error(where + std::to_string(fields) + " fields, expected " +
                               std::to_string(columns.size()));
    }
    if (rows.size() == max_rows) {
      throw std::runtime_error(where + "more than " + std::to_string(max_rows) +
                               " data rows (the limit, 64 bytes each in memory); split the "
                               "input into several jobs");
    }
    const std::vector<std::string> cells = splitCsvCells(line, fields);
    TimedRow row;
    row.line = reader.lineNumber();
    row.time_s = parseCsvNumber(cells[0], where, columns[0]);
    for (std::size_t c = 1; c < cells.size(); ++c) {
      row.values[c - 1] = parseCsvNumber(cells[c], where, columns[c]);
    }
    if (row.time_s < 0.0) {
      throw std::runtime_error(where + "time " + fmt(row.time_s) +
                               " s is negative (time starts at 0 s or later)");
    }
    if (!rows.empty()) {
      if (row.time_s == rows.back().time_s) {
        throw std::runtime_error(where + "duplicated timestamp " + fmt(row.time_s) + " s");
      }
      if (row.time_s < rows.back().time_s) {
        throw std::runtime_error(where + "time " + fmt(row.time_s) +
                                 " s goes backwards (previous row: " + fmt(rows.back().time_s) +
                                 " s)");
      }
    }
    rows.push_back(row);
  }
  if (rows.empty()) throw std::runtime_error(source + ": no data rows after the header");
  return rows;
}

std::vector<TimedRow> readTimedCsv(const std::string& path,
                                   const std::vector<std::string>& columns) {
  std::ifstream in = openTextInput(path, "a CSV file with the header " + headerOf(columns));
  return readTimedCsv(in, path, columns);
}

void writeWrenchLogCsv(std::ostream& out, const std::vector<TimedRow>& rows) {
  const auto& cols = wrenchLogColumns();
  for (size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
  out << '\n';
  CsvBlockWriter cells(out);
  for (const TimedRow& r : rows) {
    cells.cell(r.time_s, false);
    for (std::size_t c = 0; c < r.values.size(); ++c)
      cells.cell(r.values[c], c + 1 == r.values.size());
  }
  cells.flush();
}

void writeWrenchLogCsv(const std::string& path, const std::vector<TimedRow>& rows) {
  writeFileAtomically(path, [&](std::ostream& out) { writeWrenchLogCsv(out, rows); });
}

}  // namespace haptictwin
