#include "job_done.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "batch_outputs.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/util/sha256.hpp"
#include "job_statistics.hpp"
#include "json_file.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {
namespace {

namespace fs = std::filesystem;

/// Largest sidecar read (bytes): a job's sidecar is a few KB (a joint's summary is ~300 bytes).
constexpr std::size_t kMaxSidecarBytes = std::size_t{16} << 20;

// A string member, "" when absent or not a string.
std::string textOf(const Json& object, const char* key) {
  const auto at = object.find(key);
  return at != object.end() && at->is_string() ? at->get<std::string>() : "";
}

// "its sidecar records KEY = A, the manifest B" for the first key whose value differs, "" when
// the settings are the same.
std::string settingsDifference(const Json& recorded, const BatchJob& job) {
  const std::string here = job.where == "command line" ? "the command line" : "the manifest";
  std::map<std::string, std::string> then;
  if (recorded.is_object()) {
    for (const auto& [key, value] : recorded.items()) {
      then[key] = value.is_string() ? value.get<std::string>() : value.dump();
    }
  }
  // Both maps are sorted: the first key (in either) whose values differ is named.
  std::map<std::string, std::string> keys = then;
  keys.insert(job.settings.begin(), job.settings.end());
  for (const auto& entry : keys) {
    const std::string& key = entry.first;
    const auto a = then.find(key);
    const auto b = job.settings.find(key);
    const std::string k = shownInput(key);
    if (a == then.end()) {
      return "its sidecar records no " + k + ", " + here + " " + k + " = " + shownInput(b->second);
    }
    if (b == job.settings.end()) {
      return "its sidecar records " + k + " = " + shownInput(a->second) + ", " + here + " none";
    }
    if (a->second != b->second) {
      return "its sidecar records " + k + " = " + shownInput(a->second) + ", " + here + " " +
             shownInput(b->second);
    }
  }
  return "";
}

// The row of a done job, from its sidecar's summary.
JobResult resultOf(const Json& sidecar, const BatchJob& job, const std::string& output_sha256) {
  JobResult r;
  r.ok = r.done = true;
  r.output_sha256 = output_sha256;
  for (const JobOutputFile& f : jobOutputFiles(job)) r.outputs.push_back(f.path);
  const Json summary = sidecar.value("summary", Json::object());
  auto number = [&](const Json& o, const char* key) {
    const auto at = o.find(key);
    return at != o.end() && at->is_number() ? at->get<double>() : 0.0;
  };
  auto whole = [&](const Json& o, const char* key) {
    const auto at = o.find(key);
    return at != o.end() && at->is_number_unsigned() ? at->get<std::uint64_t>() : 0;
  };
  r.steps = whole(summary, "steps");
  r.simulated_s = number(summary, "simulated_time_s");
  r.wall_s = number(summary, "wall_time_s");
  r.refused_steps = whole(summary, "refused_steps");
  std::string hits;
  const Json joints = summary.value("joints", Json::array());
  for (const Json& joint : joints) {
    if (!joint.is_object()) continue;
    r.max_speed = std::max(r.max_speed, number(joint, "max_speed"));
    const std::string name = textOf(joint, "name");
    if (whole(joint, "steps_at_lower")) hits += (hits.empty() ? "" : ", ") + name + " lower";
    if (whole(joint, "steps_at_upper")) hits += (hits.empty() ? "" : ", ") + name + " upper";
  }
  r.limits_hit = limitsHitText(hits, r.refused_steps);
  return r;
}

DoneCheck runAgain(std::string why) {
  DoneCheck c;
  c.why = std::move(why);
  return c;
}

}  // namespace

const std::string& FileHashes::of(const std::string& path) {
  const auto at = by_path_.find(path);
  if (at != by_path_.end()) return at->second;
  return by_path_.emplace(path, sha256HexOfFile(path)).first->second;
}

DoneCheck checkJobDone(const BatchJob& job, FileHashes& hashes) {
  try {
    const std::vector<JobOutputFile> files = jobOutputFiles(job);
    const std::string& sidecar_path = files.back().path;
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(sidecar_path, ec))) return runAgain("no sidecar");
    Json sidecar;
    try {
      sidecar = readJsonFile(sidecar_path, kMaxSidecarBytes, "a sidecar");
    } catch (const std::exception& e) {
      return runAgain(std::string("its sidecar cannot be read: ") + e.what());
    }
    if (!sidecar.is_object())
      return runAgain("its sidecar " + shownPath(sidecar_path) +
                      " is not a sidecar (not a JSON object)");
    if (!fs::exists(fs::symlink_status(job.output, ec))) {
      return runAgain("its CSV " + shownPath(job.output) + " is not there");
    }
    const std::string recorded = textOf(sidecar, "output_sha256");
    std::string csv_sha256;
    try {
      csv_sha256 = sha256HexOfFile(job.output);
    } catch (const std::exception& e) {
      return runAgain(std::string("its CSV cannot be read: ") + e.what());
    }
    if (recorded.empty() || recorded != csv_sha256) {
      return runAgain(
          "the CSV does not match its sidecar's sha256 (a publication cut short, or "
          "a CSV changed since)");
    }
    for (const Json& o : sidecar.value("outputs", Json::array())) {
      const std::string path = o.is_string() ? o.get<std::string>() : "";
      if (path.empty() || !fs::is_regular_file(fs::symlink_status(path, ec))) {
        return runAgain("its output " + (path.empty() ? o.dump() : shownPath(path)) +
                        " listed in its sidecar is not there");
      }
    }
    const std::string changed = settingsDifference(sidecar.value("settings", Json()), job);
    if (!changed.empty()) return runAgain(changed);
    std::string input_sha256;
    try {
      input_sha256 = hashes.of(job.input);
    } catch (const std::exception& e) {
      return runAgain(std::string("its input cannot be read: ") + e.what());
    }
    if (textOf(sidecar, "input_sha256") != input_sha256) {
      return runAgain("its input " + shownPath(job.input) +
                      " changed since (its sha256 is not the one its sidecar records)");
    }
    std::string model_sha256;
    try {
      if (job.twin.model.urdf.empty()) {
        Sidecar builtin;  // a built-in's text: no file read, no model built
        setModelSource(builtin, job.twin.model);
        model_sha256 = builtin.model_sha256;
      } else {
        model_sha256 = hashes.of(job.twin.model.urdf);
      }
    } catch (const std::exception& e) {
      return runAgain(std::string("its model cannot be read: ") + e.what());
    }
    if (textOf(sidecar, "model_sha256") != model_sha256) {
      return runAgain("its model " + textOf(sidecar, "model_file") +
                      " changed since (its sha256 is not the one its sidecar records)");
    }
    DoneCheck c;
    c.done = true;
    c.result = resultOf(sidecar, job, csv_sha256);
    return c;
  } catch (const std::exception& e) {
    return runAgain(e.what());
  }
}

std::vector<std::size_t> jobsNotDone(const std::vector<BatchJob>& jobs,
                                     const std::vector<std::size_t>& which,
                                     std::vector<JobResult>& results, std::ostream& notes) {
  FileHashes hashes;
  std::vector<std::size_t> to_run;
  for (const std::size_t j : which) {
    DoneCheck c = checkJobDone(jobs[j], hashes);
    if (c.done) {
      results[j] = std::move(c.result);
    } else {
      notes << "note: " << jobs[j].where << ": re-running: " << c.why << "\n";
      to_run.push_back(j);
    }
  }
  return to_run;
}

}  // namespace haptictwin::app
