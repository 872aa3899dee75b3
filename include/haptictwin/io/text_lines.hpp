// Line-by-line reading of text inputs (CSV logs, manifests) with bounds: what a hostile file can
// make the reader hold is one line of at most `max_line_bytes`, never the whole file. Also the
// checks every text input shares: a UTF-8 byte-order mark is skipped, a NUL byte means the file
// is not text, and a directory or a device is named as such instead of reading as empty.
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <stdexcept>
#include <string>
#include <utility>

#include "haptictwin/io/input_file.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin {

class TextLineReader {
 public:
  /// Lines longer than `max_line_bytes` (without the line break) are refused. `source` names
  /// the input in messages ("log.csv", "<stdin>").
  TextLineReader(std::istream& in, std::string source, std::size_t max_line_bytes)
      : in_(in), source_(std::move(source)), max_line_bytes_(max_line_bytes) {}

  /// The next line without its "\n" or "\r\n"; false at the end of the input. Throws
  /// std::runtime_error "source:line: ..." for a NUL byte or an over-long line.
  bool next(std::string& line) {
    line.clear();
    std::streambuf* buf = in_.rdbuf();
    if (buf == nullptr) return false;
    bool any = false;
    for (int c; (c = buf->sbumpc()) != std::char_traits<char>::eof();) {
      if (!any) ++line_no_;
      any = true;
      if (c == '\n') break;
      if (c == '\0') {
        throw std::runtime_error(where() + "NUL byte at column " + std::to_string(line.size() + 1) +
                                 ": not a text file");
      }
      if (line.size() == max_line_bytes_) {
        throw std::runtime_error(where() + "line longer than " + std::to_string(max_line_bytes_) +
                                 " bytes (starts " + quoteInput(line) + ")");
      }
      line += static_cast<char>(c);
    }
    if (!any) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // BOM
    return true;
  }

  /// The number of the last line next() returned (1: the first line).
  std::uint64_t lineNumber() const { return line_no_; }
  /// "source:line: ", the prefix of every message about the last line.
  std::string where() const { return source_ + ":" + std::to_string(line_no_) + ": "; }
  const std::string& source() const { return source_; }

 private:
  std::istream& in_;
  std::string source_;
  std::size_t max_line_bytes_;
  std::uint64_t line_no_ = 0;  // blank lines are not bounded: no int overflow
};

/// Opens `path` for reading `what` ("a wrench log", "the manifest"). Throws std::runtime_error
/// "path: <inputFileProblem> (expected <what>)" when it does not exist, is a dangling link, a
/// directory or another non-regular file (a FIFO would block and is read twice for the
/// sidecar's checksum), or cannot be opened (errno's reason). A `how_to_make` ("record one with
/// ...") follows "; " when there is no such file.
inline std::ifstream openTextInput(const std::string& path, const std::string& what,
                                   const std::string& how_to_make = "") {
  const std::string expected = " (expected " + what + ")";
  const std::string problem = inputFileProblem(path);
  if (!problem.empty()) {
    const bool missing = problem == "no such file" && !how_to_make.empty();
    throw std::runtime_error(shownPath(path) + ": " + problem + expected +
                             (missing ? ": " + how_to_make : ""));
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(shownPath(path) + ": " + openFailure(errno) + expected);
  return in;
}

}  // namespace haptictwin
