#include "batch_manifest.hpp"

#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_fields.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "key_value_lines.hpp"

namespace haptictwin::app {
namespace {

// Keys whose value is a path or a name (text entries of the job's table): a " #" may be part of
// it ("runs/take #3.csv"), so a comment after them is refused rather than silently cutting it.
bool takesAPathOrName(const std::string& key) {
  const OptionEntry<BatchJob>* e = findEntry(batchJobTable(), key);
  return e != nullptr && takesPathOrName(*e);
}

}  // namespace

std::vector<BatchJob> readManifest(std::istream& in, const std::string& raw_source,
                                   std::size_t max_jobs) {
  const std::string source = shownPath(raw_source);  // a path may be binary
  // No line bound of its own: the job bound (max_jobs) and the line length bound it.
  KeyValueReader reader(in, source, std::numeric_limits<std::uint64_t>::max());
  std::vector<BatchJob> jobs;
  std::map<std::string, std::uint64_t> key_lines;  // the keys of the current job, at their line
  for (KeyValueLine kv; reader.next(kv);) {
    const std::string where = reader.where();
    if (kv.is_section) {
      if (jobs.size() == max_jobs) {
        throw std::runtime_error(where + ": more than " + std::to_string(max_jobs) +
                                 " jobs (the limit); split the manifest");
      }
      jobs.emplace_back();
      jobs.back().name = kv.section;
      jobs.back().where = where + " [" + shownInput(jobs.back().name) + "]";
      key_lines.clear();
      continue;
    }
    if (jobs.empty()) throw std::runtime_error(where + ": key before the first [job] section");
    const auto [it, inserted] = key_lines.emplace(kv.key, kv.line);
    if (!inserted) {
      throw std::runtime_error(
          keyGivenTwice(where, kv.key, std::to_string(it->second), jobs.back().where));
    }
    if (takesAPathOrName(kv.key)) refuseCommentAfterText(where, kv);
    try {
      // "jobs.ini:3 [a]: m-main = 0: ...": the line, the job and the key.
      setJobOption(jobs.back(), kv.key, kv.value,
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
