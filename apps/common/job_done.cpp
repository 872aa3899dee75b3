#include "job_done.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "batch_outputs.hpp"
#include "haptictwin/engine/engine_options.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/util/sha256.hpp"
#include "job_sidecar.hpp"
#include "job_statistics.hpp"
#include "sidecar.hpp"

namespace haptictwin::app {
namespace {

namespace fs = std::filesystem;

/// The sidecar keys that are not what the job computes, or are checked against the files
/// (hashes, outputs): a moved line or a renamed job (defined_at, job) runs nothing again.
const char* const kNotCompared[] = {"job",          "defined_at",         "settings",
                                    "outputs",      "output_sha256",      "waypoints_sha256",
                                    "input_sha256", "model_sha256",       "summary",
                                    "scene_sha256", "contact_mesh_sha256"};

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

std::string shownValue(const Json& v) {
  return v.is_string() ? shownInput(v.get<std::string>()) : shownInput(v.dump());
}

// "its sidecar records KEY = A, this job B" for the first key (in `now`'s order, nested objects
// named a.b) whose value differs between `then` (recorded) and `now`, "" when none does.
std::string fieldDifference(const Json& then, const Json& now, const std::string& prefix) {
  for (const auto& [key, value] : now.items()) {
    if (prefix.empty() &&
        std::find(std::begin(kNotCompared), std::end(kNotCompared), key) != std::end(kNotCompared))
      continue;
    const std::string name = prefix + shownInput(key);
    const auto at = then.find(key);
    if (at == then.end()) {
      return "its sidecar records no " + name + ", this job " + name + " = " + shownValue(value);
    }
    if (value.is_object() && at->is_object()) {
      const std::string inner = fieldDifference(*at, value, name + ".");
      if (!inner.empty()) return inner;
    } else if (*at != value) {
      return "its sidecar records " + name + " = " + shownValue(*at) + ", this job " +
             shownValue(value);
    }
  }
  return "";
}

// The recorded start configuration (rad or m); throws naming the key when it is not a list of
// numbers.
Eigen::VectorXd recordedQ0(const Json& sidecar) {
  const auto at = sidecar.find("q0");
  if (at == sidecar.end() || !at->is_array() || at->size() > 4096) {
    throw std::runtime_error("its sidecar's q0 is not a list of numbers");
  }
  Eigen::VectorXd q0(static_cast<Eigen::Index>(at->size()));
  for (std::size_t i = 0; i < at->size(); ++i) {
    if (!(*at)[i].is_number())
      throw std::runtime_error("its sidecar's q0 is not a list of numbers");
    q0[static_cast<Eigen::Index>(i)] = (*at)[i].get<double>();
  }
  return q0;
}

// The first difference between what `sidecar` records and what `job` would record now (its
// settings, then every field, then the engine), "" when none: no file is read.
std::string recordDifference(const Json& sidecar, const BatchJob& job) {
  const std::string changed = settingsDifference(sidecar.value("settings", Json()), job);
  if (!changed.empty()) return changed;
  // q0 as recorded: a q0 the job sets is in its settings, else it is its model's home, and the
  // model's sha256 is compared.
  const std::string field =
      fieldDifference(sidecar, sidecarFields(describeJob(job, recordedQ0(sidecar))), "");
  if (!field.empty()) return field;
  const Json summary = sidecar.value("summary", Json::object());
  const std::string engine = summary.is_object() ? textOf(summary, "engine") : "";
  const std::string expected = toString(job.twin.engine.kind);
  if (engine != expected) {
    return "its sidecar records engine = " + shownInput(engine) + ", this job " + expected;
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

DoneCheck runAgain(std::string why, bool absent = false) {
  DoneCheck c;
  c.why = std::move(why);
  c.absent = absent;
  return c;
}

// checkJobDone after its existence check: `missing` are the job's files (of `files`) that are
// not there.
DoneCheck checkRecordAndFiles(const BatchJob& job, FileHashes& hashes,
                              const std::vector<JobOutputFile>& files,
                              const std::vector<JobOutputFile>& missing) {
  auto isMissing = [&](const std::string& path) {
    return std::any_of(missing.begin(), missing.end(),
                       [&](const JobOutputFile& f) { return f.path == path; });
  };
  const std::string& sidecar_path = files.back().path;
  std::error_code ec;
  if (isMissing(sidecar_path)) return runAgain("no sidecar", true);
  Json sidecar;
  try {
    sidecar = readSidecarFile(sidecar_path);
  } catch (const std::exception& e) {
    return runAgain(std::string("its sidecar cannot be read: ") + e.what());
  }
  if (!sidecar.is_object())
    return runAgain("its sidecar " + shownPath(sidecar_path) +
                    " is not a sidecar (not a JSON object)");
  // What it records first, from its text alone; then the files, each hashed once.
  try {
    const std::string changed = recordDifference(sidecar, job);
    if (!changed.empty()) return runAgain(changed);
  } catch (const std::exception& e) {
    return runAgain(e.what());
  }
  if (isMissing(job.output)) {
    return runAgain("its CSV " + shownPath(job.output) + " is not there", true);
  }
  for (const Json& o : sidecar.value("outputs", Json::array())) {
    const std::string path = o.is_string() ? o.get<std::string>() : "";
    if (path.empty() || !fs::is_regular_file(fs::symlink_status(path, ec))) {
      return runAgain("its output " + (path.empty() ? o.dump() : shownPath(path)) +
                          " listed in its sidecar is not there",
                      true);
    }
  }
  std::string csv_sha256;
  try {
    csv_sha256 = sha256HexOfFile(job.output);
  } catch (const std::exception& e) {
    return runAgain(std::string("its CSV cannot be read: ") + e.what());
  }
  if (!sidecarVouchesFor(sidecar, csv_sha256)) {
    return runAgain(
        "the CSV does not match its sidecar's sha256 (a publication cut short, or "
        "a CSV changed since)");
  }
  if (files.size() == 3) {  // the waypoints, between the CSV and the sidecar
    const std::string& waypoints = files[1].path;
    if (isMissing(waypoints)) {
      return runAgain("its waypoints " + shownPath(waypoints) + " are not there", true);
    }
    std::string now;
    try {
      now = sha256HexOfFile(waypoints);
    } catch (const std::exception& e) {
      return runAgain(std::string("its waypoints cannot be read: ") + e.what());
    }
    if (textOf(sidecar, "waypoints_sha256") != now) {
      return runAgain("its waypoints " + shownPath(waypoints) +
                      " do not match its sidecar's waypoints_sha256 (changed since, or a "
                      "sidecar written before it was recorded)");
    }
  }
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
  if (job.twin.contact.enabled() && !job.twin.contact.scene.empty()) {
    std::string scene_sha256;
    try {
      scene_sha256 = hashes.of(job.twin.contact.scene);
    } catch (const std::exception& e) {
      return runAgain(std::string("its scene cannot be read: ") + e.what());
    }
    if (textOf(sidecar, "scene_sha256") != scene_sha256) {
      return runAgain("its scene " + shownPath(job.twin.contact.scene) +
                      " changed since (its sha256 is not the one its sidecar records)");
    }
  }
  // The collision meshes (scene's and twin's) the job loaded, each against its file now.
  const auto meshes = sidecar.find("contact_mesh_sha256");
  if (meshes != sidecar.end() && meshes->is_object()) {
    for (const auto& [path, recorded] : meshes->items()) {
      std::string now;
      try {
        now = hashes.of(path);
      } catch (const std::exception& e) {
        return runAgain("its collision mesh cannot be read: " + std::string(e.what()));
      }
      if (!recorded.is_string() || recorded.get<std::string>() != now) {
        return runAgain("its collision mesh " + shownPath(path) +
                        " changed since (its sha256 is not the one its sidecar records)");
      }
    }
  }
  DoneCheck c;
  c.done = true;
  c.result = resultOf(sidecar, job, csv_sha256);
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
    std::error_code ec;
    // The one existence check of the job's own files; every answer below carries it.
    std::vector<JobOutputFile> missing;
    for (const JobOutputFile& f : files) {
      if (!fs::is_regular_file(fs::symlink_status(f.path, ec))) missing.push_back(f);
    }
    DoneCheck c = checkRecordAndFiles(job, hashes, files, missing);
    c.missing = std::move(missing);
    return c;
  } catch (const std::exception& e) {
    return runAgain(e.what());
  }
}

std::string absentReason(const DoneCheck& check) {
  if (check.missing.empty()) return "";
  const JobOutputFile& f = check.missing.front();
  return "its " + f.role + " " + shownPath(f.path) + " is not there";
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
