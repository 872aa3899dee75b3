#include "haptictwin/io/csv_cells.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_fields.hpp"

namespace haptictwin {

std::size_t countCsvFields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

std::vector<std::string> splitCsvCells(const std::string& line, std::size_t count) {
  std::vector<std::string> out;
  out.reserve(count);
  std::size_t begin = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t comma = std::min(line.find(',', begin), line.size());
    out.push_back(trimBlanks(std::string_view(line).substr(begin, comma - begin)));
    begin = comma + 1;
  }
  return out;
}

bool isBlankLine(const std::string& line) {
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

double parseCsvNumber(const std::string& cell, const std::string& where,
                      const std::string& column) {
  double v = 0.0;
  const char* b = cell.data();
  const char* e = b + cell.size();
  const auto res = std::from_chars(b, e, v);
  // from_chars also reads "nan" and "inf": refused below as not finite, not as not a number.
  if (cell.empty() || res.ptr != e ||
      (res.ec != std::errc() && res.ec != std::errc::result_out_of_range)) {
    throw std::runtime_error(where + "column '" + column + "': " + quoteInput(cell) +
                             " is not a number");
  }
  if (res.ec == std::errc::result_out_of_range) {
    throw std::runtime_error(where + "column '" + column + "': " + quoteInput(cell) +
                             " is outside the range of a double");
  }
  if (!std::isfinite(v)) {
    throw std::runtime_error(where + "column '" + column + "': " + quoteInput(cell) +
                             " is not finite");
  }
  return v;
}

}  // namespace haptictwin
