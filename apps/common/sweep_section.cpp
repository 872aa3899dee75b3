#include "sweep_section.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

#include "batch_job.hpp"
#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_fields.hpp"
#include "option_tables.hpp"
#include "sweep_glob.hpp"

namespace haptictwin::app {
namespace {

// The keys that choose the model: a sweep that varies robot leaves them to its robots. A list is
// the truth here: modelOptionTable's entries carry no property telling the keys that choose the
// model (model, urdf, base, tip) from those that tune it (scale, q0, clamp-initial).
bool choosesTheModel(const std::string& key) {
  return key == "model" || key == "urdf" || key == "base" || key == "tip";
}

// The key's own parser on a scratch job: the message names `where`, the key and the value.
void checkValue(const std::string& key, const std::string& value, const std::string& where) {
  BatchJob scratch;
  try {
    setJobOption(scratch, key, value, where);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
}

// The line of `key` in `keys`, or 0.
std::uint64_t lineOf(const std::vector<SweepKey>& keys, const std::string& key) {
  for (const SweepKey& k : keys) {
    if (k.key == key) return k.line;
  }
  return 0;
}

// "a | b | c" -> its trimmed items; empty ones refused naming the line and the item.
std::vector<std::string> splitItems(const std::string& value, const std::string& at,
                                    const std::string& key) {
  if (value.empty()) {
    throw std::runtime_error(at + ": vary " + key + " has no items (write vary " + key +
                             " = a | b | c)");
  }
  std::vector<std::string> items;
  for (std::size_t start = 0;;) {
    const std::size_t bar = value.find('|', start);
    items.push_back(trimBlanks(value.substr(start, bar - start)));
    if (items.back().empty()) {
      throw std::runtime_error(at + ": item " + std::to_string(items.size()) + " of vary " + key +
                               " is empty (items are separated by '|')");
    }
    if (bar == std::string::npos) return items;
    start = bar + 1;
  }
}

// The items of a vary line: each checked by its key's parser, or a glob's matches (input,
// urdf), at most `max_items`.
std::vector<std::string> varyItems(const SweepKey& k, const std::string& value,
                                   std::size_t max_items) {
  std::vector<std::string> items;
  const std::vector<std::string> listed = splitItems(value, k.where, k.key);
  // The files a sweep ranges over; other path keys (output, a waypoint file) name one file.
  const bool globs = k.key == "input" || k.key == "urdf";
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const std::string at = k.where + " item " + std::to_string(i + 1);
    if (items.size() == max_items) {  // this item would be one too many
      throw std::runtime_error(at + ": vary " + k.key + " has more than " +
                               std::to_string(max_items) +
                               " items (the limit of jobs in a manifest); split the manifest");
    }
    if (globs && isGlobPattern(listed[i])) {
      for (std::string& f : globRegularFiles(listed[i], at, max_items - items.size())) {
        items.push_back(std::move(f));
      }
    } else {
      if (k.key != kSweepRobotKey) checkValue(k.key, listed[i], at);
      items.push_back(listed[i]);
    }
  }
  return items;
}

// A robot chooses the model: beside vary robot, model/urdf/base/tip would contradict it.
void refuseModelBesideRobot(const SweepSection& sweep, const SweepKey& k) {
  const auto clash = [&k](const std::string& model_key, std::uint64_t model_line,
                          std::uint64_t vary_line) {
    throw std::runtime_error(k.where + ": " + model_key + " (line " + std::to_string(model_line) +
                             ") and vary robot (line " + std::to_string(vary_line) +
                             ") both choose the model: set model, urdf, base and tip in the "
                             "[robot NAME] sections that vary robot names, or vary " +
                             model_key + " instead");
  };
  if (k.key == kSweepRobotKey) {
    for (const SweepKey& other : sweep.keys) {
      if (choosesTheModel(other.key)) clash(other.key, other.line, k.line);
    }
  } else if (const std::uint64_t robot_line = lineOf(sweep.keys, kSweepRobotKey);
             robot_line != 0 && choosesTheModel(k.key)) {
    clash(k.key, k.line, robot_line);
  }
}

}  // namespace

bool takesAPathOrName(const std::string& key) {
  const OptionEntry<BatchJob>* e = findEntry(batchJobTable(), key);
  return e != nullptr && takesPathOrName(*e);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool isVaryKey(const std::string& key) {
  return key == "vary" ||
         (key.size() > 4 && key.compare(0, 4, "vary") == 0 && (key[4] == ' ' || key[4] == '\t'));
}

std::string sectionKind(const std::string& header, const std::string& where, std::string& name) {
  for (const std::string kind : {"sweep", "robot"}) {
    const std::string prefix = kind + " ";
    if (header.size() > prefix.size() && header.compare(0, prefix.size(), prefix) == 0 &&
        header[prefix.size()] != ' ' && header[prefix.size()] != '\t') {
      name = header.substr(prefix.size());
      return kind;
    }
    // The first word is the kind in any case, alone or followed by blanks: meant as one.
    const std::size_t word = std::min(header.find_first_of(" \t"), header.size());
    std::string first = header.substr(0, word);
    for (char& c : first) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (first == kind) {
      throw std::runtime_error(where + ": [" + shownInput(header) + "]: write [" + kind +
                               " NAME] (one blank, then the name)");
    }
  }
  return "";
}

std::string SweepSection::where(const std::string& job) const {
  return source + ":" + std::to_string(line) + " [sweep " + shownInput(name) +
         (job.empty() ? "" : ": " + shownInput(job)) + "]";
}

const SweepKey* SweepSection::find(const std::string& key) const {
  for (const SweepKey& k : keys) {
    if (k.key == key) return &k;
  }
  return nullptr;
}

void addSweepLine(SweepSection& sweep, const KeyValueLine& kv, const std::string& where,
                  std::size_t max_items) {
  SweepKey k;
  k.key = kv.key;
  k.line = kv.line;
  k.where = where + " [sweep " + shownInput(sweep.name) + "]";
  if (isVaryKey(k.key)) {
    k.varied = true;
    k.key = trimBlanks(k.key.substr(4));
    if (k.key.empty()) {
      throw std::runtime_error(k.where + ": 'vary' needs a key: vary KEY = a | b | c");
    }
  }
  const bool is_template = k.key == "name" || k.key == "output";
  if (k.varied && is_template) {
    throw std::runtime_error(k.where + ": " + k.key + " cannot be varied: it is a template that " +
                             "each job fills in (" + k.key +
                             " = out/{scale}.csv, with a placeholder of each varied key)");
  }
  if (k.key == kSweepRobotKey && !k.varied) {
    throw std::runtime_error(k.where +
                             ": 'robot' is given as vary robot = a | b (the names of "
                             "[robot NAME] sections or built-in models); for one robot, use "
                             "model = NAME or urdf = FILE");
  }
  if (k.varied && k.key != kSweepRobotKey && findEntry(batchJobTable(), k.key) == nullptr) {
    std::vector<std::string> keys = jobOptionKeys();
    keys.push_back(kSweepRobotKey);
    const std::string hint = didYouMean(k.key, keys);
    throw std::runtime_error(k.where + ": vary " + quoteInput(k.key) + ": unknown key" +
                             (hint.empty() ? "" : "; " + hint));
  }
  if (takesAPathOrName(k.key) || k.key == kSweepRobotKey) refuseCommentAfterText(k.where, kv);

  // Each key once, varied or fixed, templates included.
  std::uint64_t first = lineOf(sweep.keys, k.key);
  if (k.key == "name" && sweep.name_line) first = sweep.name_line->line;
  if (k.key == "output" && sweep.output_line) first = sweep.output_line->line;
  if (first != 0) {
    throw std::runtime_error(keyGivenTwice(where, k.key, std::to_string(first), sweep.where()));
  }
  refuseModelBesideRobot(sweep, k);

  if (is_template) {
    k.items = {kv.value};
    (k.key == "name" ? sweep.name_line : sweep.output_line) = k;
    return;
  }
  if (!k.varied) {
    checkValue(k.key, kv.value, k.where);
    k.items = {kv.value};
    sweep.keys.push_back(k);
    return;
  }
  k.items = varyItems(k, kv.value, max_items);
  sweep.keys.push_back(std::move(k));
}

void finishSweep(SweepSection& sweep) {
  if (!sweep.output_line) {
    throw std::runtime_error(sweep.where() +
                             ": the sweep has no output template: add output = "
                             "out/{...}.csv with a placeholder of each varied key");
  }
  for (const std::optional<SweepKey>* t : {&sweep.output_line, &sweep.name_line}) {
    if (*t && (*t)->items[0].empty()) {
      throw std::runtime_error((*t)->where + ": " + (*t)->key + " is empty: give a template");
    }
  }
  std::set<std::string> known = {"sweep"};
  for (const SweepKey& k : sweep.keys) {
    known.insert(k.key);
    if (k.varied) known.insert(k.key + ".index");
    if (takesAPathOrName(k.key)) known.insert(k.key + ".stem");
  }
  const auto explain = [&sweep](const std::string& placeholder) -> std::string {
    const std::size_t dot = placeholder.find('.');
    const std::string key = placeholder.substr(0, dot);
    const std::string part = dot == std::string::npos ? "" : placeholder.substr(dot + 1);
    const SweepKey* k = sweep.find(key);
    if (key == "name" || key == "output") return "the templates cannot use " + key;
    if (k == nullptr && (key == kSweepRobotKey || findEntry(batchJobTable(), key) != nullptr)) {
      return "this sweep does not set " + key;
    }
    if (k != nullptr && part == "index" && !k->varied) {
      return key + " is fixed in this sweep; .index is for varied keys";
    }
    if (k != nullptr && part == "stem" && !takesAPathOrName(key)) {
      return key + " is not a path; .stem is for keys that take a path";
    }
    return "";
  };
  sweep.output_template = SweepTemplate(sweep.output_line->items[0], "output",
                                        sweep.output_line->where, known, explain);
  if (sweep.name_line) {
    known.insert({"output", "output.stem"});
    const auto explain_name = [&explain](const std::string& p) {
      return p == "output" || p == "output.stem" ? "" : explain(p);
    };
    sweep.name_template = SweepTemplate(sweep.name_line->items[0], "name", sweep.name_line->where,
                                        known, explain_name);
  }
}

std::size_t sweepJobCount(const SweepSection& sweep, std::size_t jobs_before,
                          std::size_t max_jobs) {
  std::uint64_t count = 1;
  bool overflow = false;
  std::vector<std::string> factors;
  for (const SweepKey& k : sweep.keys) {
    if (!k.varied) continue;
    factors.push_back(std::to_string(k.items.size()));
    overflow = overflow || __builtin_mul_overflow(count, std::uint64_t{k.items.size()}, &count);
  }
  std::uint64_t total = 0;
  overflow = overflow || __builtin_add_overflow(count, std::uint64_t{jobs_before}, &total);
  if (!overflow && total <= max_jobs) return static_cast<std::size_t>(count);
  std::string product;
  for (const std::string& f : factors) product += (product.empty() ? "" : " x ") + f;
  const std::string shown_count =
      overflow ? "more than 18446744073709551615" : std::to_string(count);
  if (factors.size() > 1) product += " = " + shown_count;
  if (factors.empty()) product = shown_count;
  throw std::runtime_error(
      sweep.where() + ": expands to " + product + " jobs" +
      (jobs_before > 0 && !overflow ? ", " + std::to_string(total) + " with the jobs before it"
                                    : "") +
      ": more than " + std::to_string(max_jobs) + " (the limit); split the manifest");
}

void addRobotLine(RobotSection& robot, const KeyValueLine& kv, const std::string& where) {
  const std::string at = where + " [robot " + shownInput(robot.name) + "]";
  if (findEntry(modelOptionTable(), kv.key) == nullptr) {
    std::vector<std::string> keys;  // in the table's order: model first
    for (const OptionEntry<ModelOptions>& e : modelOptionTable()) keys.push_back(e.key);
    const std::string hint = didYouMean(kv.key, keys);
    throw std::runtime_error(
        at + ": " + quoteInput(kv.key) + " is not a model key: a [robot NAME] section takes only " +
        joined(keys) + " (set the other keys in the sweep)" + (hint.empty() ? "" : "; " + hint));
  }
  if (takesAPathOrName(kv.key)) refuseCommentAfterText(at, kv);
  if (const std::uint64_t first = lineOf(robot.keys, kv.key)) {
    throw std::runtime_error(keyGivenTwice(where, kv.key, std::to_string(first), robot.where));
  }
  checkValue(kv.key, kv.value, at);
  robot.keys.push_back({kv.key, {kv.value}, false, kv.line, at});
}

void finishRobot(const RobotSection& robot) {
  if (lineOf(robot.keys, "model") == 0 && lineOf(robot.keys, "urdf") == 0) {
    throw std::runtime_error(robot.where +
                             ": the robot section sets neither model nor urdf: name a built-in "
                             "model (model = panda) or a URDF (urdf = FILE, base, tip)");
  }
}

}  // namespace haptictwin::app
