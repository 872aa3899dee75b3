#include "command_line.hpp"

#include <algorithm>
#include <fstream>
#include <vector>

#include "haptictwin/errors.hpp"
#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "key_value_lines.hpp"
#include "option_table.hpp"

namespace po = boost::program_options;

namespace haptictwin::app {
namespace {

std::vector<std::string> longNames(const po::options_description& desc) {
  std::vector<std::string> names;
  for (const auto& d : desc.options()) {
    if (!d->long_name().empty()) names.push_back(d->long_name());
  }
  return names;
}

// Options that were folded into others: the old name, the one that replaced it. Refused like any
// unknown option, but the error names the replacement rather than the closest spelling.
struct RetiredOption {
  const char* name;
  const char* replacement;
};
constexpr RetiredOption kRetiredOptions[] = {
    // One model of the haptic robot: the ROS 2 device's FK and the reach check (docs/ros2.md).
    {"ros2-robot-model", "haptic-robot"},
    {"ros2-robot-base-link", "haptic-robot-base-link"},
    {"ros2-robot-flange-link", "haptic-robot-flange-link"},
};

// "--X is now --Y" when `name` is retired and this tool has its replacement, or "".
std::string retiredHint(const std::string& name, const po::options_description& desc,
                        const char* dashes) {
  for (const RetiredOption& r : kRetiredOptions) {
    if (name == r.name && desc.find_nothrow(r.replacement, false) != nullptr) {
      return std::string(dashes) + r.name + " is now " + dashes + r.replacement;
    }
  }
  return "";
}

// "; did you mean '--duration'?" for "--duraton=5", or "".
std::string suggestOption(const std::string& typed, const po::options_description& desc) {
  std::string name = typed.substr(0, typed.find('='));
  name.erase(0, name.find_first_not_of('-'));
  std::string hint = retiredHint(name, desc, "--");
  if (hint.empty()) hint = didYouMean(name, longNames(desc), "--");
  return hint.empty() ? "" : "; " + hint;
}

bool isRepeatable(const po::option_description& d) {
  return dynamic_cast<const po::typed_value<std::vector<std::string>>*>(d.semantic().get()) !=
         nullptr;
}

// argv after argv[0], each "--bool true" joined into "--bool=true": Boost takes no token after
// an option with an implicit value (BoolValue), so a bare "--plots" means true and a bool word
// after it is its value.
std::vector<std::string> joinBoolValues(int argc, const char* const* argv,
                                        const po::options_description& desc) {
  std::vector<std::string> args(argv + std::min(argc, 1), argv + argc);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const po::option_description* d =
        a.size() > 2 && a.compare(0, 2, "--") == 0 && a.find('=') == std::string::npos
            ? desc.find_nothrow(a.substr(2), false)
            : nullptr;
    bool word = false;
    if (d != nullptr && isBoolValue(*d) && i + 1 < args.size()) {
      try {
        parseBoolValueOption(args[i + 1]);
        word = true;
      } catch (const std::invalid_argument&) {
      }
    }
    out.push_back(word ? a + "=" + args[++i] : a);
  }
  return out;
}

}  // namespace

std::string describeFailure(const std::exception& e) {
  const bool about_options = dynamic_cast<const CommandLineError*>(&e) != nullptr ||
                             dynamic_cast<const po::error*>(&e) != nullptr;
  return std::string(e.what()) + (about_options ? " (see --help)" : "");
}

void checkOptions(const std::function<void()>& check) {
  try {
    check();
  } catch (const std::invalid_argument& e) {
    throw CommandLineError(e.what());
  } catch (const ParameterError& e) {
    throw CommandLineError(e.what());
  }
}

void parseCommandLine(int argc, const char* const* argv, const po::options_description& desc,
                      po::variables_map& vm, OptionOrigins& origins,
                      const po::positional_options_description* positional) {
  namespace style = po::command_line_style;
  po::parsed_options parsed(&desc);
  try {
    po::command_line_parser parser(joinBoolValues(argc, argv, desc));
    parser.options(desc).style(style::default_style & ~style::allow_guessing);
    if (positional != nullptr) parser.positional(*positional);
    parsed = parser.run();
    po::store(parsed, vm);
  } catch (const po::unknown_option& e) {
    throw CommandLineError(e.what() + suggestOption(e.get_option_name(), desc));
  } catch (const po::error& e) {
    throw CommandLineError(e.what());
  }
  for (const po::option& o : parsed.options) origins.emplace(o.string_key, OptionOrigin{0, ""});
}

void parseCommandLine(int argc, const char* const* argv, const po::options_description& desc,
                      po::variables_map& vm) {
  OptionOrigins origins;
  parseCommandLine(argc, argv, desc, vm, origins);
}

void storeConfig(std::istream& in, const std::string& source, int layer,
                 const po::options_description& desc, po::variables_map& vm,
                 OptionOrigins& origins) {
  KeyValueReader reader(in, source, kMaxConfigLines);
  po::parsed_options parsed(&desc);
  std::map<std::string, std::string> lines;  // key -> its lines, "3" or "3,5,9"
  std::map<std::string, std::string> first_value;
  for (KeyValueLine kv; reader.next(kv);) {
    const std::string where = reader.where();
    if (kv.is_section) {
      throw CommandLineError(where + ": a config file has no sections, got [" +
                             shownInput(kv.section) + "]: write the options as key = value lines");
    }
    const po::option_description* d = desc.find_nothrow(kv.key, false);
    if (d == nullptr) {
      std::string hint = retiredHint(kv.key, desc, "");
      if (hint.empty()) hint = didYouMean(kv.key, longNames(desc));
      throw CommandLineError(where + ": unknown key " + quoteInput(kv.key) +
                             (hint.empty() ? "; the keys are the long options" : "; " + hint));
    }
    const std::string line = std::to_string(kv.line);
    const auto [at, first] = lines.emplace(kv.key, line);
    if (!first && !isRepeatable(*d)) {
      throw CommandLineError(keyGivenTwice(where, kv.key, at->second));
    }
    if (!first) at->second += "," + line;
    if (isTextValue(*d)) {
      try {
        refuseCommentAfterText(where, kv);
      } catch (const std::runtime_error& e) {
        throw CommandLineError(e.what());
      }
    }
    try {
      boost::any scratch;  // the option's own type refuses a bad value here, naming the line
      d->semantic()->parse(scratch, {kv.value}, true);
    } catch (const po::error& e) {
      throw CommandLineError(where + ": " + kv.key + " = " + shownOptionText(kv.value) + ": " +
                             e.what());
    }
    first_value.emplace(kv.key, kv.value);
    po::option o;
    o.string_key = kv.key;
    o.value.push_back(kv.value);
    o.original_tokens = {kv.key, kv.value};
    parsed.options.push_back(std::move(o));
  }
  po::store(parsed, vm);
  for (const auto& [key, at] : lines) {
    const bool once = at.find(',') == std::string::npos;
    origins.emplace(
        key, OptionOrigin{layer, source + ":" + at + ": " + key +
                                     (once ? " = " + shownOptionText(first_value[key]) : "")});
  }
}

void storeConfigFile(const std::string& path, int layer, const po::options_description& desc,
                     po::variables_map& vm, OptionOrigins& origins) {
  std::ifstream file = openTextInput(path, "a --config file (key = value lines)");
  storeConfig(file, shownPath(path), layer, desc, vm, origins);
}

void notifyOptions(const po::options_description& desc, po::variables_map& vm,
                   const OptionOrigins& origins) {
  for (auto& [key, value] : vm) {
    const po::option_description* d = desc.find_nothrow(key, false);
    if (d == nullptr) continue;  // not an option (a value a caller stored)
    try {
      d->semantic()->notify(value.value());
    } catch (const std::invalid_argument& e) {
      const auto origin = origins.find(key);
      std::string what = e.what();
      if (origin == origins.end() || origin->second.where.empty()) throw CommandLineError(what);
      const std::string named = "--" + key + ": ";
      if (what.compare(0, named.size(), named) == 0) what.erase(0, named.size());
      throw CommandLineError(origin->second.where + ": " + what);
    }
  }
}

}  // namespace haptictwin::app
