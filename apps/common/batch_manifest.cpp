#include "batch_manifest.hpp"

#include <cstdint>
#include <map>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_fields.hpp"
#include "haptictwin/io/text_lines.hpp"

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

// Keys whose value is a path or a name (text entries of the job's table): a " #" there may be
// part of it ("runs/take #3.csv"), so a comment after them is refused rather than silently
// cutting the value.
bool takesAPathOrName(const std::string& key) {
  const OptionEntry<BatchJob>* e = findEntry(batchJobTable(), key);
  return e != nullptr && e->kind == OptionKind::kText && e->unit == kTextValue;
}

}  // namespace

std::vector<BatchJob> readManifest(std::istream& in, const std::string& raw_source,
                                   std::size_t max_jobs) {
  const std::string source = shownPath(raw_source);  // a path may be binary
  TextLineReader reader(in, source, kMaxKeyValueLineBytes);
  std::vector<BatchJob> jobs;
  std::map<std::string, std::uint64_t> key_lines;  // the keys of the current job, at their line
  std::string line;
  while (reader.next(line)) {
    const std::string where = source + ":" + std::to_string(reader.lineNumber());
    bool comment_cut = false;
    const std::string t = stripComment(line, comment_cut);
    if (t.empty()) continue;
    if (t.front() == '[') {
      if (t.back() != ']' || t.size() < 3) {
        throw std::runtime_error(where + ": a section header is [job name], got " + quoteInput(t));
      }
      if (jobs.size() == max_jobs) {
        throw std::runtime_error(where + ": more than " + std::to_string(max_jobs) +
                                 " jobs (the limit); split the manifest");
      }
      jobs.emplace_back();
      jobs.back().name = trimBlanks(t.substr(1, t.size() - 2));
      jobs.back().where = where + " [" + shownInput(jobs.back().name) + "]";
      key_lines.clear();
      continue;
    }
    const auto eq = t.find('=');
    if (eq == std::string::npos) {
      throw std::runtime_error(where + ": expected key = value, got " + quoteInput(t));
    }
    if (jobs.empty()) throw std::runtime_error(where + ": key before the first [job] section");
    const std::string key = trimBlanks(t.substr(0, eq));
    const auto [it, inserted] = key_lines.emplace(key, reader.lineNumber());
    if (!inserted) {
      throw std::runtime_error(where + ": " + quoteInput(key) + " is already set at line " +
                               std::to_string(it->second) + " in " + jobs.back().where +
                               "; a key may appear once per job");
    }
    if (comment_cut && takesAPathOrName(key)) {
      throw std::runtime_error(
          where + ": " + quoteInput(key) + " = " + quoteInput(trimBlanks(t.substr(eq + 1))) +
          " is followed by a '#' after a blank, which would be cut as a comment: write the "
          "comment on a line of its own (a " +
          key + " that contains \" #\" cannot be given)");
    }
    try {
      // "jobs.ini:3 [a]: m-main = 0: ...": the line, the job and the key.
      setJobOption(jobs.back(), key, trimBlanks(t.substr(eq + 1)),
                   where + " [" + shownInput(jobs.back().name) + "]");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  if (jobs.empty()) throw std::runtime_error(source + ": the manifest has no [job] section");
  std::map<std::string, std::string> first_with_name;  // job name -> where it was defined
  for (const BatchJob& j : jobs) {
    const auto [it, inserted] = first_with_name.emplace(j.name, j.where);
    if (!inserted) {
      throw std::runtime_error(j.where + ": the job name " + quoteInput(j.name) +
                               " is already used by " + it->second + "; job names must be unique");
    }
    checkJob(j);
  }
  return jobs;
}

std::vector<BatchJob> readManifest(const std::string& path) {
  std::ifstream in = openTextInput(path, "a batch manifest");
  return readManifest(in, path);
}

}  // namespace haptictwin::app
