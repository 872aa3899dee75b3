// The cells of one CSV line, as the strict readers (timed_csv, joint_samples) split and parse
// them: comma-separated, trimmed of blanks, numbers in full double range and finite.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace haptictwin {

/// The number of comma-separated fields of `line` (1 for a line without a comma).
std::size_t countCsvFields(const std::string& line);

/// The first `count` comma-separated cells of `line`, each trimmed (trimBlanks).
std::vector<std::string> splitCsvCells(const std::string& line, std::size_t count);

/// True when `line` holds only blanks (space, tab, carriage return) or nothing.
bool isBlankLine(const std::string& line);

/// `cell` as a finite double. Throws std::runtime_error "<where>column '<column>': '<cell>' is
/// not a number" (or "is outside the range of a double", "is not finite"); `where` is the
/// "file:line: " prefix of TextLineReader::where().
double parseCsvNumber(const std::string& cell, const std::string& where, const std::string& column);

}  // namespace haptictwin
