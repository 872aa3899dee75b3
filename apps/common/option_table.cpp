#include "option_table.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

std::string shownOptionText(const std::string& text) {
  return shownInput(text);
}

std::string exactText(const double* v, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i ? "," : "") + shortestText(v[i]);
  return out;
}

bool readFiniteNumber(const std::string& text, double& v) {
  // std::from_chars, not std::stod: the whole text in decimal or scientific notation, as Boost
  // read a double before the tables; no leading blanks, no hexadecimal ("0x1e" is a slip, not
  // 30), no locale. A leading '+' is taken, as Boost took it.
  const char* b = text.data();
  const char* e = b + text.size();
  const bool plus = b != e && *b == '+';
  if (plus) ++b;
  if (b == e || (plus && (*b == '+' || *b == '-'))) return false;
  const auto res = std::from_chars(b, e, v, std::chars_format::general);
  return res.ec == std::errc() && res.ptr == e && std::isfinite(v);
}

std::vector<std::string> splitList(const std::string& text) {
  std::string s = text;
  for (char& c : s) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string token; in >> token;) out.push_back(token);
  return out;
}

double parseNumberOption(const std::string& text, const OptionRange* range) {
  double v = 0.0;
  if (!readFiniteNumber(text, v)) {
    throw std::invalid_argument(quoteInput(text) + " is not a finite number" +
                                (range ? " (accepted: " + describeRange(*range) + ")" : ""));
  }
  if (range != nullptr) checkInRange(*range, v);
  return v;
}

double parseLimitOption(const std::string& text, const OptionRange* range) {
  if (text == "inf" || text == "infinity") return std::numeric_limits<double>::infinity();
  try {
    return parseNumberOption(text, range);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + "; or inf for no limit");
  }
}

bool parseFlagOption(const std::string& text) {
  if (text != "true" && text != "false") {
    throw std::invalid_argument(quoteInput(text) + ": expected true or false");
  }
  return text == "true";
}

bool parseBoolValueOption(const std::string& text) {
  for (const char* yes : {"true", "1", "yes", "on"}) {
    if (text == yes) return true;
  }
  for (const char* no : {"false", "0", "no", "off"}) {
    if (text == no) return false;
  }
  throw std::invalid_argument(quoteInput(text) + ": expected true or false");
}

void checkEnumOption(const std::string& text, const std::vector<std::string>& known) {
  for (const std::string& k : known) {
    if (text == k) return;
  }
  throw std::invalid_argument(quoteInput(text) + knownAndClosest(text, known));
}

bool isTextValue(const boost::program_options::option_description& d) {
  return dynamic_cast<const TextValue*>(d.semantic().get()) != nullptr;
}

bool isBoolValue(const boost::program_options::option_description& d) {
  return dynamic_cast<const BoolValue*>(d.semantic().get()) != nullptr;
}

std::string describeHelp(const std::string& help, const std::string& unit, OptionKind kind,
                         const std::vector<std::string>& known) {
  std::string out = help;
  if (kind == OptionKind::kEnum) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : " | ") + k;
    out += " (" + list + ")";
  }
  if (unit != kDimensionless && unit != kTextValue && !unit.empty()) out += " (" + unit + ")";
  return out;
}

void throwUnknownKey(const std::string& key, const std::vector<std::string>& known,
                     const std::string& where) {
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  const std::string hint = didYouMean(key, known);
  throw std::invalid_argument(where + ": unknown key " + quoteInput(key) +
                              (hint.empty() ? " (known: " + list + ")" : "; " + hint));
}

}  // namespace haptictwin::app
