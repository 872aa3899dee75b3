#include "batch_outputs.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "app_options.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/input_file.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {
namespace {

namespace fs = std::filesystem;

struct Seen {
  const BatchJob* job;
  JobOutputFile file;
};

std::string describe(const Seen& s) {
  return s.job->where + " (" + s.file.role + " " + shownPath(s.file.path) + ")";
}

}  // namespace

std::string normalisedInput(const std::string& path) {
  std::error_code ec;
  return fs::weakly_canonical(fs::absolute(path, ec), ec).string();
}

void InputIndex::add(const std::string& path, std::string role, std::string where) {
  const std::size_t i = inputs_.size();
  inputs_.push_back({path, std::move(role), std::move(where)});
  by_path_.emplace(normalisedInput(path), i);  // the first of equal inputs is named
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) by_id_.emplace(std::make_pair(st.st_dev, st.st_ino), i);
}

const InputIndex::Input* InputIndex::find(const std::string& output) const {
  // An output is its input when its path resolves to the input's (a symbolic link at the output
  // is refused by checkOutputTarget, so only its directory is resolved), or under another name
  // when it is the same file (a hard link, or the output followed through a link): same inode.
  const auto at = by_path_.find(normalisedOutputPath(output));
  if (at != by_path_.end()) return &inputs_[at->second];
  struct stat st {};
  if (::stat(output.c_str(), &st) != 0) return nullptr;
  const auto id = by_id_.find(std::make_pair(st.st_dev, st.st_ino));
  return id == by_id_.end() ? nullptr : &inputs_[id->second];
}

std::string normalisedOutputPath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (fs::weakly_canonical(p.parent_path(), ec) / p.filename()).string();
}

void createOutputDirectory(const std::string& output) {
  const fs::path dir = fs::path(output).parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    // create_directories says only "File exists" for a dangling link on the way: name it.
    for (fs::path p = dir; !p.empty() && p != p.parent_path(); p = p.parent_path()) {
      std::error_code e;
      if (fs::is_symlink(fs::symlink_status(p, e)) && !fs::exists(p, e)) {
        const std::string on_the_way =
            p == dir ? "" : "cannot create its directory " + shownPath(dir.string()) + ": ";
        throw std::runtime_error(shownPath(output) + ": " + on_the_way + "its directory " +
                                 shownPath(p.string()) + " " + inputFileProblem(p.string()) +
                                 ": create its target, remove the link, or choose an output in "
                                 "another directory");
      }
    }
    throw std::runtime_error(shownPath(output) + ": cannot create its directory " +
                             shownPath(dir.string()) + " (" + ec.message() +
                             "): make it a directory you can write to, or choose an output in "
                             "another directory");
  }
}

std::vector<JobOutputFile> jobOutputFiles(const BatchJob& job) {
  const std::string stem = stemOf(job.output);
  std::vector<JobOutputFile> files = {{job.output, "trajectory"}};
  if (job.waypoint_tolerance > 0.0) files.push_back({stem + ".waypoints.csv", "waypoints"});
  files.push_back({stem + ".json", "sidecar"});
  return files;
}

namespace {

// Every job's inputs and URDFs.
InputIndex jobInputs(const std::vector<BatchJob>& jobs) {
  InputIndex inputs;
  for (const BatchJob& job : jobs) {
    inputs.add(job.input, "input", job.where);
    if (!job.twin.model.urdf.empty()) inputs.add(job.twin.model.urdf, "URDF", job.where);
    if (!job.twin.contact.scene.empty()) inputs.add(job.twin.contact.scene, "scene", job.where);
  }
  return inputs;
}

}  // namespace

void checkRunOutput(const std::string& flag, const std::string& path,
                    const std::vector<BatchJob>& jobs,
                    const std::vector<std::pair<std::string, std::string>>& inputs) {
  const std::string named = flag + " " + shownPath(path);
  try {
    checkOutputTarget(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(flag + ": " + e.what());
  }
  InputIndex read = jobInputs(jobs);
  for (const auto& [in, role] : inputs) {
    if (!in.empty()) read.add(in, role, "this run");  // "": no manifest (a job from flags)
  }
  if (const InputIndex::Input* in = read.find(path)) {
    throw std::runtime_error(named + " is the " + in->role + " of " + in->where + " (" +
                             shownPath(in->path) +
                             "): writing it would destroy that input; choose another path");
  }
  const std::string key = normalisedOutputPath(path);
  for (const BatchJob& job : jobs) {
    for (const JobOutputFile& file : jobOutputFiles(job)) {
      if (normalisedOutputPath(file.path) == key) {
        throw std::runtime_error(named + " is the " + file.role + " of " + job.where + " (" +
                                 shownPath(file.path) + "): choose another path");
      }
    }
  }
  try {
    createOutputDirectory(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(flag + ": " + e.what());
  }
}

void checkJobOutputs(const std::vector<BatchJob>& jobs, OutputDirectories directories) {
  // Keyed, not compared pairwise: n log n for the allowed 100,000 jobs (docs/limits.md).
  const InputIndex inputs = jobInputs(jobs);
  std::map<std::string, Seen> outputs;  // by normalised path
  for (const BatchJob& job : jobs) {
    for (const JobOutputFile& file : jobOutputFiles(job)) {
      const Seen here{&job, file};
      try {
        checkOutputTarget(file.path);
      } catch (const std::exception& e) {
        throw std::runtime_error(job.where + ": " + file.role + ": " + e.what());
      }
      const std::string key = normalisedOutputPath(file.path);
      const auto [it, fresh] = outputs.emplace(key, here);
      if (!fresh) {
        throw std::runtime_error(describe(here) + " and " + describe(it->second) +
                                 " are the same file " + shownPath(key) +
                                 ": every job needs its own output (the sidecar is <stem>.json, "
                                 "the waypoints <stem>.waypoints.csv)");
      }
      if (const InputIndex::Input* in = inputs.find(file.path)) {
        throw std::runtime_error(describe(here) + " is the " + in->role + " of " + in->where +
                                 " (" + shownPath(in->path) +
                                 "): writing it would destroy that input; choose another output");
      }
    }
  }
  if (directories == OutputDirectories::kLeave) return;
  // Every output of a job shares the trajectory's directory; each directory is created once
  // (a look-up per job at the limit of 100,000 jobs, not a system call).
  std::set<std::string> made;
  for (const BatchJob& job : jobs) {
    if (!made.insert(fs::path(job.output).parent_path().string()).second) continue;
    try {
      createOutputDirectory(job.output);
    } catch (const std::exception& e) {
      throw std::runtime_error(job.where + ": trajectory: " + e.what());
    }
  }
}

}  // namespace haptictwin::app
