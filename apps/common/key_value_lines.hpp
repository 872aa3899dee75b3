// The one key = value grammar of the text inputs a user writes: --config files and the batch
// manifest (docs/batch.md, "Manifest"). A line is blank, a comment (its first non-blank character
// is '#' or ';'), a [section] header, or key = value. The rest of a line from a '#' that follows a
// blank is a comment ("duration = 30  # s"); a '#' inside a value ("runs/#3.csv") is part of it.
// Keys and values are trimmed of blanks. A UTF-8 byte-order mark and "\r\n" line ends are taken;
// a NUL byte, a line longer than kMaxKeyValueLineBytes or more than `max_lines` lines are refused
// (TextLineReader).
#pragma once

#include <cstdint>
#include <istream>
#include <string>

#include "haptictwin/io/text_lines.hpp"

namespace haptictwin::app {

/// One line of content: a [section] header or a key = value pair.
struct KeyValueLine {
  bool is_section = false;
  std::string section;       ///< the header's name, trimmed ("a" for "[ a ]")
  std::string key, value;    ///< trimmed; the value without its trailing comment
  bool comment_cut = false;  ///< a trailing comment was cut from the value
  std::uint64_t line = 0;    ///< 1-based line number
};

/// Reads the lines of content of `in`, skipping blanks and comments. `source` names the input
/// in messages ("session.ini"), already shown as a path is (shownPath).
class KeyValueReader {
 public:
  KeyValueReader(std::istream& in, std::string source, std::uint64_t max_lines);

  /// The next line of content; false at the end. Throws std::runtime_error "source:line: ..."
  /// for a line that is not key = value nor [section] (and the reader's bounds).
  bool next(KeyValueLine& out);

  /// "source:line" of the line last read.
  std::string where() const;
  const std::string& source() const { return source_; }

 private:
  TextLineReader reader_;
  std::string source_;
  std::uint64_t max_lines_;
};

/// "<where>: 'key' is already set at line <first_lines>[ in <scope>]; a key may appear once
/// (remove one of the lines)": the one message of a key given twice in a --config file or in a
/// manifest's job (`scope`, "jobs.ini:1 [a]"; "" for a config file).
std::string keyGivenTwice(const std::string& where, const std::string& key,
                          const std::string& first_lines, const std::string& scope = "");

/// Throws std::runtime_error "<where>: 'key' = 'value' is followed by a '#' after a blank ..."
/// when a comment was cut from the value of a key whose value is a path or a name (a " #" may
/// be part of it: "runs/take #3.csv"), rather than silently cutting the value.
void refuseCommentAfterText(const std::string& where, const KeyValueLine& kv);

}  // namespace haptictwin::app
