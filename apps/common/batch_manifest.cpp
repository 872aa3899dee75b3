#include "batch_manifest.hpp"

#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>

#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/io/text_fields.hpp"
#include "haptictwin/io/text_lines.hpp"
#include "key_value_lines.hpp"
#include "sweep_expand.hpp"
#include "sweep_section.hpp"

namespace haptictwin::app {
namespace {

// A [job]'s name and output are taken as written: a brace there is most likely a placeholder
// meant for a sweep, which would silently name a literal file "o/{scale}.csv".
void refuseBraces(const BatchJob& job) {
  for (const auto& [key, value] : {std::pair{"name", &job.name}, {"output", &job.output}}) {
    if (value->find_first_of("{}") != std::string::npos) {
      throw std::runtime_error(job.where + ": " + key + " " + quoteInput(*value) +
                               " holds a brace: {KEY} placeholders are for [sweep NAME] "
                               "sections; a [job]'s " +
                               key +
                               " is taken as written and "
                               "cannot hold '{' or '}'");
    }
  }
}

// A [job] or [sweep NAME] section, in file order: an index in the jobs or in the sweeps.
struct Section {
  bool is_sweep = false;
  std::size_t index = 0;
  bool open = true;  ///< still being read
};

// The manifest's jobs in file order, each sweep expanded, checked (checkJob) and with unique
// names. `jobs` are moved from.
std::vector<BatchJob> expandManifest(const std::vector<Section>& order, std::vector<BatchJob>& jobs,
                                     const std::vector<SweepSection>& sweeps,
                                     const std::map<std::string, RobotSection>& robots) {
  std::vector<BatchJob> all;
  std::vector<std::string> varied;  // per job: a sweep's varied items, "" for a [job]
  for (const Section& s : order) {
    if (s.is_sweep) {
      expandSweep(sweeps[s.index], robots, all, varied);
    } else {
      refuseBraces(jobs[s.index]);
      all.push_back(std::move(jobs[s.index]));
      varied.emplace_back();
    }
  }
  std::map<std::string, std::size_t> first_with_name;  // job name -> its index
  for (std::size_t i = 0; i < all.size(); ++i) {
    const BatchJob& j = all[i];
    const auto [it, inserted] = first_with_name.emplace(j.name, i);
    if (!inserted) {
      const std::size_t first = it->second;
      const bool sweep = !varied[i].empty() || !varied[first].empty();
      const auto told = [&](std::size_t k) { return varied[k].empty() ? "" : " " + varied[k]; };
      throw std::runtime_error(
          j.where + told(i) + ": the job name " + quoteInput(j.name) + " is already used by " +
          all[first].where + told(first) + "; job names must be unique" +
          (sweep ? ": add a placeholder of a varied key ({KEY} or {KEY.index}) to the sweep's "
                   "name template (or to its output template, when it has no name template)"
                 : ""));
    }
    checkJob(j);
  }
  return all;
}

}  // namespace

std::vector<BatchJob> readManifest(std::istream& in, const std::string& raw_source,
                                   std::size_t max_jobs) {
  const std::string source = shownPath(raw_source);  // a path may be binary
  // No line bound of its own: the job bound (max_jobs) and the line length bound it.
  KeyValueReader reader(in, source, std::numeric_limits<std::uint64_t>::max());
  std::vector<BatchJob> jobs;  // the [job] sections
  std::vector<SweepSection> sweeps;
  std::map<std::string, RobotSection> robots;
  std::vector<Section> order;                      // the [job] and [sweep] sections in file order
  std::size_t planned = 0;                         // the jobs they expand to
  RobotSection* robot = nullptr;                   // the section being read, if a robot
  std::map<std::string, std::uint64_t> key_lines;  // the keys of the current job, at their line
  const auto finishSection = [&] {
    if (!order.empty() && order.back().is_sweep && order.back().open) {
      finishSweep(sweeps.back());
      planned += sweepJobCount(sweeps.back(), planned, max_jobs);
    }
    if (!order.empty()) order.back().open = false;
    if (robot != nullptr) finishRobot(*robot);
    robot = nullptr;
  };
  for (KeyValueLine kv; reader.next(kv);) {
    const std::string where = reader.where();
    if (kv.is_section) {
      finishSection();
      std::string name;
      const std::string kind = sectionKind(kv.section, where, name);
      if (kind == "robot") {
        RobotSection r{name, where + " [robot " + shownInput(name) + "]", {}};
        const auto [it, inserted] = robots.emplace(name, r);
        if (!inserted) {
          throw std::runtime_error(r.where + ": the robot name " + quoteInput(name) +
                                   " is already used by " + it->second.where +
                                   "; robot names must be unique");
        }
        robot = &it->second;
        continue;
      }
      if (kind == "sweep") {
        sweeps.emplace_back();
        sweeps.back().name = name;
        sweeps.back().source = source;
        sweeps.back().line = kv.line;
        order.push_back({true, sweeps.size() - 1});
        continue;
      }
      if (planned == max_jobs) {
        throw std::runtime_error(where + ": more than " + std::to_string(max_jobs) +
                                 " jobs (the limit); split the manifest");
      }
      ++planned;
      jobs.emplace_back();
      jobs.back().name = kv.section;
      jobs.back().where = where + " [" + shownInput(jobs.back().name) + "]";
      order.push_back({false, jobs.size() - 1});
      key_lines.clear();
      continue;
    }
    if (robot != nullptr) {
      addRobotLine(*robot, kv, where);
      continue;
    }
    if (order.empty()) {
      throw std::runtime_error(where + ": key before the first [job] or [sweep NAME] section");
    }
    if (order.back().is_sweep) {
      addSweepLine(sweeps.back(), kv, where, max_jobs);
      continue;
    }
    if (isVaryKey(kv.key)) {
      throw std::runtime_error(where + " [" + shownInput(jobs.back().name) +
                               "]: " + quoteInput(kv.key) +
                               ": vary lines belong in a [sweep NAME] section");
    }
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
  finishSection();
  if (order.empty()) {
    throw std::runtime_error(source + ": the manifest has no [job] or [sweep NAME] section");
  }
  return expandManifest(order, jobs, sweeps, robots);
}

std::vector<BatchJob> readManifest(const std::string& path) {
  std::ifstream in = openTextInput(path, "a batch manifest");
  return readManifest(in, path);
}

}  // namespace haptictwin::app
