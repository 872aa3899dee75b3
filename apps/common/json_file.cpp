#include "json_file.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"

namespace haptictwin::app {

Json readJsonFile(const std::string& path, std::size_t max_bytes, const std::string& what) {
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
  if (in.bad()) throw std::runtime_error(shownPath(path) + ": read error (expected " + what + ")");
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error(shownPath(path) + ": not valid JSON (expected " + what +
                             "): " + e.what());
  }
}

}  // namespace haptictwin::app
