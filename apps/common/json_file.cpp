#include "json_file.hpp"

#include <fstream>
#include <iterator>
#include <new>
#include <stdexcept>
#include <vector>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"

namespace haptictwin::app {
namespace {

// Refuses, before the parser builds anything, nesting deeper than kMaxJsonDepth (nlohmann holds
// each level as a heap node: 10 MB of "[[[..." took 396 MB, 120 MB ended in bad_alloc) and an
// object of more than kMaxJsonObjectMembers (Json is an ordered_json, whose insert is linear: 16
// MiB of one object's keys parsed for hours). Strings are skipped (a bracket in a name is no
// nesting); other bad JSON is left to the parser.
void checkShape(const std::string& text, const std::string& path, const std::string& what) {
  std::vector<std::size_t> members;  // per open level: its members so far; 0 for an array
  std::vector<bool> is_object;
  std::size_t line = 1;
  bool in_string = false;
  const auto refuse = [&](std::size_t i, const std::string& why) {
    throw std::runtime_error(shownPath(path) + ":" + std::to_string(line) + ": byte " +
                             std::to_string(i + 1) + ": " + why + ", the most read as " + what +
                             " (docs/limits.md)");
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (is_object.size() == kMaxJsonDepth) {
        refuse(i, "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
      }
      is_object.push_back(c == '{');
      members.push_back(1);
    } else if ((c == ']' || c == '}') && !is_object.empty()) {
      is_object.pop_back();
      members.pop_back();
    } else if (c == ',' && !is_object.empty() && is_object.back() &&
               ++members.back() > kMaxJsonObjectMembers) {
      refuse(i, "an object of more than " + std::to_string(kMaxJsonObjectMembers) + " members");
    }
  }
}
}  // namespace

Json readJsonFile(const std::string& path, std::size_t max_bytes, const std::string& what) {
  try {
    std::ifstream in = openTextInput(path, what);
    std::string text;
    char buf[1 << 16];
    while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
      const auto n = static_cast<std::size_t>(in.gcount());
      if (text.size() + n > max_bytes) {
        throw std::runtime_error(shownPath(path) + ": larger than " + std::to_string(max_bytes) +
                                 " bytes, the most read as " + what + " (docs/limits.md)");
      }
      text.append(buf, n);
    }
    if (in.bad()) {
      throw std::runtime_error(shownPath(path) + ": read error (expected " + what + ")");
    }
    checkShape(text, path, what);
    try {
      return Json::parse(text);
    } catch (const Json::parse_error& e) {
      throw std::runtime_error(shownPath(path) + ": not valid JSON (expected " + what +
                               "): " + e.what());
    }
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(shownPath(path) + ": out of memory reading it as " + what +
                             " (docs/limits.md)");
  }
}

}  // namespace haptictwin::app
