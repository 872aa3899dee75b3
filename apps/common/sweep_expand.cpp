#include "sweep_expand.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "haptictwin/io/closest_names.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/model/builtin_models.hpp"

namespace haptictwin::app {
namespace {

using Settings = std::vector<std::pair<std::string, std::string>>;

// The model keys of each item of `vary robot`, in its order.
std::vector<Settings> robotSettings(const SweepSection& sweep, const SweepKey& vary,
                                    const std::map<std::string, RobotSection>& robots) {
  const std::vector<std::string> builtins = listBuiltinModels();
  std::vector<Settings> out;
  for (std::size_t i = 0; i < vary.items.size(); ++i) {
    const std::string& item = vary.items[i];
    const std::string at = vary.where + " item " + std::to_string(i + 1);
    const auto it = robots.find(item);
    Settings s;
    if (it != robots.end()) {
      for (const SweepKey& k : it->second.keys) {
        if (const SweepKey* also = sweep.find(k.key)) {
          throw std::runtime_error(at + ": robot " + quoteInput(item) + " sets " + k.key + " (" +
                                   k.where + ") and so does the sweep (line " +
                                   std::to_string(also->line) + "): set it in one place");
        }
        s.emplace_back(k.key, k.items[0]);
      }
    } else if (std::find(builtins.begin(), builtins.end(), item) != builtins.end()) {
      s.emplace_back("model", item);
    } else {
      std::vector<std::string> names = builtins;
      for (const auto& r : robots) names.push_back(r.first);
      const std::string hint = didYouMean(item, names);
      throw std::runtime_error(at + ": unknown robot " + quoteInput(item) +
                               ": neither a [robot NAME] section of the manifest (" +
                               std::to_string(robots.size()) + " of them) nor a built-in model (" +
                               joined(builtins) + ")" + (hint.empty() ? "" : "; " + hint));
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

void expandSweep(const SweepSection& sweep, const std::map<std::string, RobotSection>& robots,
                 std::vector<BatchJob>& jobs, std::vector<std::string>& varied_items) {
  std::vector<Settings> robot_settings;
  std::vector<const SweepKey*> varied;
  std::size_t count = 1;
  for (const SweepKey& k : sweep.keys) {
    if (!k.varied) continue;
    varied.push_back(&k);
    count *= k.items.size();  // bounded by sweepJobCount(), called as the section was read
    if (k.key == kSweepRobotKey) robot_settings = robotSettings(sweep, k, robots);
  }
  std::vector<std::size_t> at(varied.size(), 0);  // the item of each vary line
  for (std::size_t n = 0; n < count; ++n) {
    std::map<std::string, std::string> values = {{"sweep", sweep.name}};
    Settings settings;
    std::vector<std::string> shown;  // "scale = 1", each varied item
    std::size_t v = 0;
    for (const SweepKey& k : sweep.keys) {
      const std::size_t pos = k.varied ? at[v++] : 0;
      const std::string& item = k.items[pos];
      values[k.key] = item;
      values[k.key + ".stem"] = pathStem(item);
      if (k.varied) {
        values[k.key + ".index"] = std::to_string(pos);
        shown.push_back(k.key + " = " + shownInput(item));
      }
      if (k.key == kSweepRobotKey) {
        settings.insert(settings.end(), robot_settings[pos].begin(), robot_settings[pos].end());
      } else {
        settings.emplace_back(k.key, item);
      }
    }
    const std::string output = sweep.output_template.render(values);
    values["output"] = output;
    values["output.stem"] = pathStem(output);
    BatchJob job;
    job.name = sweep.name_line ? sweep.name_template.render(values) : output;
    job.where = sweep.where(job.name);
    settings.emplace_back("output", output);
    try {
      for (const auto& [key, value] : settings) setJobOption(job, key, value, job.where);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
    jobs.push_back(std::move(job));
    varied_items.push_back(shown.empty() ? "(no vary line)" : "(" + joined(shown) + ")");
    for (std::size_t i = varied.size(); i-- > 0;) {  // the last vary line changes fastest
      if (++at[i] < varied[i]->items.size()) break;
      at[i] = 0;
    }
  }
}

}  // namespace haptictwin::app
