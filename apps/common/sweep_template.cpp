#include "sweep_template.hpp"

#include <algorithm>
#include <stdexcept>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

SweepTemplate::SweepTemplate(const std::string& text, const std::string& key,
                             const std::string& where, const std::set<std::string>& known,
                             const std::function<std::string(const std::string&)>& explain) {
  const std::string about = where + ": " + key + " = " + quoteInput(text);
  std::string literal;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if ((c == '{' || c == '}') && i + 1 < text.size() && text[i + 1] == c) {
      literal += c;  // {{ or }}
      ++i;
      continue;
    }
    if (c == '}') {
      throw std::runtime_error(about + ": a '}' at column " + std::to_string(i + 1) +
                               " closes no '{' (write }} for a literal brace)");
    }
    if (c != '{') {
      literal += c;
      continue;
    }
    const std::size_t close = text.find_first_of("{}", i + 1);
    if (close == std::string::npos || text[close] != '}') {
      throw std::runtime_error(about + ": the '{' at column " + std::to_string(i + 1) +
                               " is not closed by a '}' (write {{ for a literal brace)");
    }
    const std::string name = text.substr(i + 1, close - i - 1);
    if (known.count(name) == 0) {
      const std::string why = explain ? explain(name) : "";
      std::string known_list, closest;
      for (const std::string& k : known) known_list += (known_list.empty() ? "{" : ", {") + k + "}";
      for (const std::string& k : closestNames(name, {known.begin(), known.end()})) {
        closest += (closest.empty() ? "; did you mean {" : " or {") + k + "}";
      }
      throw std::runtime_error(about + ": unknown placeholder {" + shownInput(name) + "}" +
                               (why.empty() ? "" : ": " + why) + " (known here: " + known_list +
                               ")" + (closest.empty() ? "" : closest + "?"));
    }
    if (!literal.empty()) pieces_.push_back({false, literal});
    literal.clear();
    pieces_.push_back({true, name});
    if (std::find(placeholders_.begin(), placeholders_.end(), name) == placeholders_.end()) {
      placeholders_.push_back(name);
    }
    i = close;
  }
  if (!literal.empty()) pieces_.push_back({false, literal});
}

std::string SweepTemplate::render(const std::map<std::string, std::string>& values) const {
  std::string out;
  for (const Piece& p : pieces_) out += p.is_placeholder ? values.at(p.text) : p.text;
  return out;
}

std::string pathStem(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string file = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = file.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? file : file.substr(0, dot);
}

}  // namespace haptictwin::app
