#include "json_file.hpp"

#include <fstream>
#include <iterator>
#include <new>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"

namespace haptictwin::app {
namespace {

// Refuses nesting deeper than kMaxJsonDepth before the parser builds anything: nlohmann holds
// each level as a heap node, so 10 MB of "[[[..." took 396 MB and 120 MB ended in bad_alloc.
// Strings are skipped (a bracket in a name is no nesting); bad JSON is left to the parser.
void checkNesting(const std::string& text, const std::string& path, const std::string& what) {
  std::size_t depth = 0, line = 1;
  bool in_string = false;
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
      if (++depth > kMaxJsonDepth) {
        throw std::runtime_error(shownPath(path) + ":" + std::to_string(line) + ": byte " +
                                 std::to_string(i + 1) + ": nested deeper than " +
                                 std::to_string(kMaxJsonDepth) + " levels, the most read as " +
                                 what + " (docs/limits.md)");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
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
    checkNesting(text, path, what);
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
