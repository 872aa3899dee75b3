#include "key_value_lines.hpp"

#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_fields.hpp"

namespace haptictwin::app {
namespace {

// The line without its comment: whole-line '#' or ';', or '#' after a blank (space or tab).
// `cut` tells whether a comment was cut from the end of a key = value line.
std::string stripComment(const std::string& line, bool& cut) {
  cut = false;
  const std::string t = trimBlanks(line);
  if (t.empty() || t.front() == '#' || t.front() == ';') return "";
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] == '#' && (t[i - 1] == ' ' || t[i - 1] == '\t')) {
      cut = true;
      return trimBlanks(t.substr(0, i));
    }
  }
  return t;
}

}  // namespace

KeyValueReader::KeyValueReader(std::istream& in, std::string source, std::uint64_t max_lines)
    : reader_(in, source, kMaxKeyValueLineBytes),
      source_(std::move(source)),
      max_lines_(max_lines) {}

std::string KeyValueReader::where() const {
  return source_ + ":" + std::to_string(reader_.lineNumber());
}

bool KeyValueReader::next(KeyValueLine& out) {
  std::string line;
  while (reader_.next(line)) {
    if (reader_.lineNumber() > max_lines_) {
      throw std::runtime_error(where() + ": more than " + std::to_string(max_lines_) +
                               " lines (the limit of this input)");
    }
    out = KeyValueLine{};
    out.line = reader_.lineNumber();
    const std::string t = stripComment(line, out.comment_cut);
    if (t.empty()) continue;
    if (t.front() == '[') {
      if (t.back() != ']' || t.size() < 3) {
        throw std::runtime_error(where() + ": a section header is [name], got " + quoteInput(t));
      }
      out.is_section = true;
      out.section = trimBlanks(t.substr(1, t.size() - 2));
      return true;
    }
    const auto eq = t.find('=');
    if (eq == std::string::npos) {
      throw std::runtime_error(where() + ": expected key = value, got " + quoteInput(t));
    }
    out.key = trimBlanks(t.substr(0, eq));
    out.value = trimBlanks(t.substr(eq + 1));
    return true;
  }
  return false;
}

std::string keyGivenTwice(const std::string& where, const std::string& key,
                          const std::string& first_lines, const std::string& scope) {
  return where + ": " + quoteInput(key) + " is already set at line " + first_lines +
         (scope.empty() ? "" : " in " + scope) +
         "; a key may appear once (remove one of the lines)";
}

void refuseCommentAfterText(const std::string& where, const KeyValueLine& kv) {
  if (!kv.comment_cut) return;
  throw std::runtime_error(where + ": " + quoteInput(kv.key) + " = " + quoteInput(kv.value) +
                           " is followed by a '#' after a blank, which would be cut as a "
                           "comment: write the comment on a line of its own (a value of " +
                           kv.key + " that contains \" #\" cannot be given)");
}

}  // namespace haptictwin::app
