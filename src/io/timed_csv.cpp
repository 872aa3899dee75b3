#include "haptictwin/io/timed_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "haptictwin/io/atomic_file.hpp"

namespace haptictwin {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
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

std::vector<TimedRow> readTimedCsv(const std::string& path,
                                   const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::string line;
  std::string expected;
  for (const std::string& c : columns) expected += (expected.empty() ? "" : ",") + c;
  if (!std::getline(in, line) || line.find_first_not_of(" \t\r") == std::string::npos) {
    throw std::runtime_error(path + ": empty file (expected the header " + expected + ")");
  }
  const std::vector<std::string> header = splitCsv(line);
  for (size_t i = 0; i < std::max(header.size(), columns.size()); ++i) {
    if (i >= header.size()) {
      throw std::runtime_error(path + ":1: missing column '" + columns[i] + "' (expected " +
                               expected + ")");
    }
    if (i >= columns.size()) {
      throw std::runtime_error(path + ":1: unexpected column '" + header[i] + "' (expected " +
                               expected + ")");
    }
    if (header[i] != columns[i]) {
      throw std::runtime_error(path + ":1: column " + std::to_string(i + 1) + " is '" + header[i] +
                               "', expected '" + columns[i] + "' (expected " + expected + ")");
    }
  }
  std::vector<TimedRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines
    const std::vector<std::string> cells = splitCsv(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (cells.size() != columns.size()) {
      throw std::runtime_error(where + std::to_string(cells.size()) + " fields, expected " +
                               std::to_string(columns.size()));
    }
    TimedRow row;
    row.line = line_no;
    for (size_t c = 0; c < cells.size(); ++c) {
      double v = 0.0;
      const char* b = cells[c].data();
      const char* e = b + cells[c].size();
      const auto res = std::from_chars(b, e, v);
      const bool lowered_nan = cells[c] == "nan" || cells[c] == "NaN" || cells[c] == "inf" ||
                               cells[c] == "-inf" || cells[c] == "Inf";
      if (!lowered_nan && (cells[c].empty() || res.ec != std::errc() || res.ptr != e)) {
        throw std::runtime_error(where + "column '" + columns[c] + "': '" + cells[c] +
                                 "' is not a number");
      }
      if (lowered_nan || !std::isfinite(v)) {
        throw std::runtime_error(where + "column '" + columns[c] + "': " + cells[c] +
                                 " is not finite");
      }
      if (c == 0) {
        row.time_s = v;
      } else {
        row.values[c - 1] = v;
      }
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
  if (rows.empty()) throw std::runtime_error(path + ": no data rows after the header");
  return rows;
}

void writeWrenchLogCsv(const std::string& path, const std::vector<TimedRow>& rows) {
  writeFileAtomically(path, [&](std::ostream& out) {
    const auto& cols = wrenchLogColumns();
    for (size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
    out << '\n';
    char buf[64];
    for (const TimedRow& r : rows) {
      auto res = std::to_chars(buf, buf + sizeof(buf), r.time_s);
      out.write(buf, res.ptr - buf);
      for (double v : r.values) {
        res = std::to_chars(buf, buf + sizeof(buf), v);
        out << ',';
        out.write(buf, res.ptr - buf);
      }
      out << '\n';
    }
  });
}

}  // namespace haptictwin
