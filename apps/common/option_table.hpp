// One table per parameter struct: each entry is an option key (as typed, without "--"), the
// struct member it sets (and that member's C++ name), its unit, help text, default (the struct's
// own) and accepted range, and how its text is parsed. The command-line and config-file options
// (addOptions), the batch manifest keys (setOption), the --help text and the error messages are
// all built from these tables, so a key cannot exist in one tool and not in another for the same
// member, nor be parsed two ways. The tables themselves are in option_tables.hpp.
#pragma once

#include <algorithm>
#include <boost/make_shared.hpp>
#include <boost/program_options.hpp>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptictwin/errors.hpp"
#include "option_ranges.hpp"

namespace haptictwin::app {

/// How an option's text is parsed.
enum class OptionKind {
  kNumber,   ///< one finite number in the entry's unit, checked against its range
  kCount,    ///< a whole number (parseCount)
  kNumbers,  ///< a fixed count of numbers, comma separated (a pose, a wrench)
  kText,     ///< free text: a name or a path
  kList,     ///< repeatable text (one value per occurrence)
  kEnum,     ///< one of `known`
  kFlag,     ///< a switch on the command line; true or false in a manifest
  kLimit,    ///< a number in the entry's range, or inf (no limit)
  kRelease,  ///< a time in s, `never`, or a percentage of the duration (ReleaseTime)
};

/// The unit of an entry whose value has none (a ratio, a seed), and of a name, path or choice.
inline constexpr const char* kDimensionless = "dimensionless";
inline constexpr const char* kTextValue = "text";

/// `text` as an error message shows a value the user gave (quoted when it needs to be).
std::string shownOptionText(const std::string& text);

/// One option of a struct S.
template <class S>
struct OptionEntry {
  std::string key;     ///< as typed, without "--" ("m-main")
  std::string member;  ///< the C++ member it sets ("m_main_kg"), for programmers
  std::string unit;    ///< "kg", or kDimensionless / kTextValue
  std::string help;    ///< --help text, without the unit (added from `unit`)
  OptionKind kind = OptionKind::kText;
  const OptionRange* range = nullptr;  ///< numbers: from option_ranges (nullptr: any finite)
  std::vector<std::string> known;      ///< kEnum: the accepted values
  /// Parses `text` into the member; throws std::invalid_argument without naming the key.
  std::function<void(S&, const std::string&)> set;
  /// The member's value as text that `set` reads back exactly ("" for none: no default).
  std::function<std::string(const S&)> get;
  /// The default as --help shows it (shortest form); "" to show none.
  std::function<std::string(const S&)> shown;
  /// kList: empties the member before the values given are appended by `set`.
  std::function<void(S&)> clear;
  /// A one-letter alias on the command line ('o' for --output), or 0 for none.
  char short_name = 0;
  /// A path or a free-form name (pathOrNameEntry): a " #" may be part of it (takesPathOrName).
  bool path_or_name = false;
  /// A bool (flagEntry, boolEntry): bare on the command line it means true (BoolValue).
  bool boolean = false;
};

template <class S>
using OptionTable = std::vector<OptionEntry<S>>;

/// The table of a part of Outer (Outer::*part), as entries of Outer.
template <class Outer, class S>
OptionTable<Outer> project(const OptionTable<S>& table, S Outer::*part) {
  OptionTable<Outer> out;
  for (const OptionEntry<S>& e : table) {
    OptionEntry<Outer> p;
    p.key = e.key;
    p.member = e.member;
    p.unit = e.unit;
    p.help = e.help;
    p.kind = e.kind;
    p.range = e.range;
    p.known = e.known;
    p.set = [f = e.set, part](Outer& o, const std::string& t) { f(o.*part, t); };
    p.get = [f = e.get, part](const Outer& o) { return f(o.*part); };
    p.shown = [f = e.shown, part](const Outer& o) { return f(o.*part); };
    if (e.clear) p.clear = [f = e.clear, part](Outer& o) { f(o.*part); };
    p.short_name = e.short_name;
    p.path_or_name = e.path_or_name;
    p.boolean = e.boolean;
    out.push_back(std::move(p));
  }
  return out;
}

/// `to` followed by `more`.
template <class S>
OptionTable<S> concat(OptionTable<S> to, const OptionTable<S>& more) {
  to.insert(to.end(), more.begin(), more.end());
  return to;
}

/// The entry of `key`, or nullptr.
template <class S>
const OptionEntry<S>* findEntry(const OptionTable<S>& table, const std::string& key) {
  for (const OptionEntry<S>& e : table) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

/// A ParameterNamer (errors.hpp) that names each field of `table` by its option: "--" + key.
/// A field the table does not have keeps its C++ name.
template <class S>
ParameterNamer optionNamer(const OptionTable<S>& table) {
  return [&table](const std::string& field) {
    for (const OptionEntry<S>& e : table) {
      if (e.member == field) return "--" + e.key;
    }
    return field;
  };
}

/// The entry's help text with its unit and accepted values, as --help shows it.
std::string describeHelp(const std::string& help, const std::string& unit, OptionKind kind,
                         const std::vector<std::string>& known);

/// An entry whose value is a path or a name (pathOrNameEntry): a " #" may be part of it, so a
/// comment after it on a key = value line is refused (key_value_lines.hpp) rather than cut.
/// Every other value (a number, an address, a pose, a wrench) has its comment cut.
template <class S>
bool takesPathOrName(const OptionEntry<S>& e) {
  return e.path_or_name;
}

/// The Boost value of an entry that takesPathOrName(), so that a config file's reader, which
/// sees only the options_description, can tell (isTextValue).
class TextValue : public boost::program_options::typed_value<std::string> {
 public:
  TextValue() : boost::program_options::typed_value<std::string>(nullptr) {}
};
bool isTextValue(const boost::program_options::option_description& d);

/// The Boost value of a bool entry (OptionEntry::boolean): "--plots" alone means true, and
/// "--plots false" / "--plots=false" give the value (parseCommandLine joins a bool word that
/// follows it, since Boost does not take a token after an implicit value).
class BoolValue : public boost::program_options::typed_value<std::string> {
 public:
  BoolValue() : boost::program_options::typed_value<std::string>(nullptr) {
    implicit_value("true");
  }
};
bool isBoolValue(const boost::program_options::option_description& d);
/// The value semantic of `e` for a parse that only stores text (batch's job flags).
template <class S>
boost::program_options::typed_value<std::string>* textSemantic(const OptionEntry<S>& e) {
  if (e.boolean) return new BoolValue;
  if (takesPathOrName(e)) return new TextValue;
  return boost::program_options::value<std::string>();
}

/// e.set(target, text), an error prefixed "<where>: " (e.g. "--m-main: " or "jobs.ini:3 [a]:
/// m-main = 0: ").
template <class S>
void setEntry(const OptionEntry<S>& e, S& target, const std::string& text,
              const std::string& where) {
  try {
    e.set(target, text);
  } catch (const std::invalid_argument& x) {
    throw std::invalid_argument(where + ": " + x.what());
  }
}

/// The Boost.Program_options value of one entry, writing into `target` at notify.
template <class S>
boost::program_options::value_semantic* makeValueSemantic(const OptionEntry<S>& e, S& target) {
  namespace po = boost::program_options;
  const std::string where = "--" + e.key;
  if (e.kind == OptionKind::kList) {
    return po::value<std::vector<std::string>>()->notifier(
        [&e, &target, where](const std::vector<std::string>& values) {
          e.clear(target);
          for (const std::string& v : values) setEntry(e, target, v, where);
        });
  }
  po::typed_value<std::string>* v = textSemantic(e);
  const std::string current = e.get(target);
  if (!current.empty() && e.kind != OptionKind::kFlag) {     // a switch shows no default
    setEntry(e, target, current, where + " (its default)");  // the default itself is accepted
    v->default_value(current, e.shown(target));
  }
  return v->notifier(
      [&e, &target, where](const std::string& text) { setEntry(e, target, text, where); });
}

/// Adds every entry of `table` to `desc`, each writing into `target` (which, like `table`, must
/// outlive the parse).
template <class S>
void addEntry(boost::program_options::options_description& desc, const OptionEntry<S>& e,
              S& target) {
  const std::string name = e.short_name ? e.key + "," + e.short_name : e.key;
  desc.add(boost::make_shared<boost::program_options::option_description>(
      name.c_str(), makeValueSemantic(e, target),
      describeHelp(e.help, e.unit, e.kind, e.known).c_str()));
}
template <class S>
void addOptions(boost::program_options::options_description& desc, const OptionTable<S>& table,
                S& target) {
  for (const OptionEntry<S>& e : table) addEntry(desc, e, target);
}

/// Every key of `table`, sorted.
template <class S>
std::vector<std::string> tableKeys(const OptionTable<S>& table) {
  std::vector<std::string> keys;
  for (const OptionEntry<S>& e : table) keys.push_back(e.key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

/// Throws std::invalid_argument "<where>: unknown key 'modle'; did you mean 'model'?", or
/// "<where>: unknown key 'k' (known: a, b, ...)" when no known key is close.
[[noreturn]] void throwUnknownKey(const std::string& key, const std::vector<std::string>& known,
                                  const std::string& where);

/// Sets `key` of `target` from `text` (a manifest line); an unknown key is refused naming the
/// closest ones. Errors are prefixed "<where>: <key> = <value>: ", or "--key: " when `where` is
/// the option itself (a flag on the command line).
template <class S>
void setOption(const OptionTable<S>& table, S& target, const std::string& key,
               const std::string& text, const std::string& where) {
  const OptionEntry<S>* e = findEntry(table, key);
  if (e == nullptr) throwUnknownKey(key, tableKeys(table), where);
  if (e->kind == OptionKind::kList) {
    throw std::invalid_argument(where + ": " + key + " is repeatable on the command line only");
  }
  setEntry(*e, target, text,
           where == "--" + key ? where : where + ": " + key + " = " + shownOptionText(text));
}

// --- Entry builders: the parsers are defined once (option_table.cpp). ---------------------------

/// Reads all of `text` as one finite number into v; false if it is not one.
bool readFiniteNumber(const std::string& text, double& v);
/// "a,b c" -> {"a", "b", "c"}: the items of a list, comma or blank separated.
std::vector<std::string> splitList(const std::string& text);
/// A number in `unit`, checked against the range of `key` in option_ranges when it has one.
double parseNumberOption(const std::string& text, const OptionRange* range);
/// "inf" / "infinity", or a number in the range.
double parseLimitOption(const std::string& text, const OptionRange* range);
/// true or false.
bool parseFlagOption(const std::string& text);
/// One of `known`; throws "'pus' (known: tour, push, zero); did you mean 'push'?".
void checkEnumOption(const std::string& text, const std::vector<std::string>& known);
/// Exact text of n numbers, comma separated.
std::string exactText(const double* v, std::size_t n);

/// A member's address and its C++ name, written once: numberEntry<P>("m-main",
/// HT_MEMBER(P, m_main_kg), ...).
#define HT_MEMBER(S, m) &S::m, #m

template <class S>
OptionEntry<S> makeEntry(std::string key, std::string member, std::string unit, std::string help,
                         OptionKind kind) {
  OptionEntry<S> e;
  e.key = std::move(key);
  e.member = std::move(member);
  e.unit = std::move(unit);
  e.help = std::move(help);
  e.kind = kind;
  return e;
}

template <class S>
OptionEntry<S> numberEntry(const char* key, double S::*m, const char* member, const char* unit,
                           const char* help) {
  OptionEntry<S> e = makeEntry<S>(key, member, unit, help, OptionKind::kNumber);
  e.range = findOptionRange(key);
  e.set = [m, r = e.range](S& s, const std::string& t) { s.*m = parseNumberOption(t, r); };
  e.get = [m](const S& s) { return shortestText(s.*m); };  // reads back exactly
  e.shown = e.get;
  return e;
}

template <class S>
OptionEntry<S> limitEntry(const char* key, double S::*m, const char* member, const char* unit,
                          const char* help) {
  OptionEntry<S> e = numberEntry(key, m, member, unit, help);
  e.kind = OptionKind::kLimit;
  e.set = [m, r = e.range](S& s, const std::string& t) { s.*m = parseLimitOption(t, r); };
  return e;
}

template <class S, class T>
OptionEntry<S> countEntry(const char* key, T S::*m, const char* member, const char* unit,
                          const char* help, unsigned long long min, unsigned long long max) {
  OptionEntry<S> e = makeEntry<S>(key, member, unit, help, OptionKind::kCount);
  e.set = [m, min, max](S& s, const std::string& t) {
    s.*m = static_cast<T>(parseCount("", t, min, max));
  };
  e.get = [m](const S& s) { return std::to_string(s.*m); };
  e.shown = e.get;
  return e;
}

/// Text; `check` (optional) refuses a bad value by throwing std::invalid_argument.
template <class S>
OptionEntry<S> textEntry(const char* key, std::string S::*m, const char* member, const char* help,
                         std::function<void(const std::string&)> check = nullptr,
                         const char* unit = kTextValue) {
  OptionEntry<S> e = makeEntry<S>(key, member, unit, help, OptionKind::kText);
  e.set = [m, check](S& s, const std::string& t) {
    if (check) check(t);
    s.*m = t;
  };
  e.get = [m](const S& s) { return s.*m; };
  e.shown = e.get;
  return e;
}

/// A path or a free-form name (a file, a directory, a link, a job's name): a comment after it on
/// a key = value line is refused rather than cut (takesPathOrName).
template <class S>
OptionEntry<S> pathOrNameEntry(const char* key, std::string S::*m, const char* member,
                               const char* help) {
  OptionEntry<S> e = textEntry<S>(key, m, member, help);
  e.path_or_name = true;
  return e;
}

template <class S>
OptionEntry<S> enumEntry(const char* key, std::string S::*m, const char* member, const char* help,
                         std::vector<std::string> known) {
  OptionEntry<S> e =
      textEntry(key, m, member, help, [known](const std::string& t) { checkEnumOption(t, known); });
  e.kind = OptionKind::kEnum;
  e.known = std::move(known);
  return e;
}

/// One of a fixed set of an enum's values, each named by its toString(v): those words are the
/// accepted values (in --help, and in the error for another word, with the closest one); `parse`
/// reads a word into the member (it is only given one of them), toString reads it back.
template <class S, class E, class Parse>
OptionEntry<S> enumValueEntry(const char* key, E S::*m, const char* member, const char* help,
                              std::initializer_list<E> values, Parse parse) {
  OptionEntry<S> e = makeEntry<S>(key, member, kTextValue, help, OptionKind::kEnum);
  for (const E v : values) e.known.push_back(toString(v));
  e.set = [m, parse, known = e.known](S& s, const std::string& t) {
    checkEnumOption(t, known);  // names the closest word
    s.*m = parse(t);
  };
  e.get = [m](const S& s) { return std::string(toString(s.*m)); };
  e.shown = e.get;
  return e;
}

template <class S>
OptionEntry<S> flagEntry(const char* key, bool S::*m, const char* member, const char* help) {
  OptionEntry<S> e = makeEntry<S>(key, member, kDimensionless, help, OptionKind::kFlag);
  e.boolean = true;
  e.set = [m](S& s, const std::string& t) { s.*m = parseFlagOption(t); };
  e.get = [m](const S& s) { return std::string(s.*m ? "true" : "false"); };
  e.shown = e.get;
  return e;
}

/// A bool that takes a value on the command line too ("--plot false"): for a default of true,
/// which a switch (flagEntry) could not turn off. Reads what Boost's bool value read (true, 1,
/// yes, on / false, 0, no, off), so no command line that worked is refused.
bool parseBoolValueOption(const std::string& text);
template <class S>
OptionEntry<S> boolEntry(const char* key, bool S::*m, const char* member, const char* help) {
  OptionEntry<S> e = flagEntry<S>(key, m, member, help);
  e.kind = OptionKind::kEnum;
  e.known = {"true", "false"};
  e.set = [m](S& s, const std::string& t) { s.*m = parseBoolValueOption(t); };
  return e;
}

}  // namespace haptictwin::app
