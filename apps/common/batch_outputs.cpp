#include "batch_outputs.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <stdexcept>

#include "app_options.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {
namespace {

namespace fs = std::filesystem;

std::string normalisedInput(const std::string& path) {
  std::error_code ec;
  return fs::weakly_canonical(fs::absolute(path, ec), ec).string();
}

struct FileId {
  bool exists = false;
  dev_t dev{};
  ino_t ino{};
};

FileId fileId(const std::string& path) {
  struct stat st {};
  FileId id;
  if (::stat(path.c_str(), &st) == 0) id = {true, st.st_dev, st.st_ino};
  return id;
}

struct Seen {
  const BatchJob* job;
  JobOutputFile file;
};

std::string describe(const Seen& s) {
  return s.job->where + " (" + s.file.role + " " + shownPath(s.file.path) + ")";
}

}  // namespace

std::string normalisedOutputPath(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (fs::weakly_canonical(p.parent_path(), ec) / p.filename()).string();
}

std::vector<JobOutputFile> jobOutputFiles(const BatchJob& job) {
  const std::string stem = stemOf(job.output);
  std::vector<JobOutputFile> files = {{job.output, "trajectory"}};
  if (job.waypoint_tolerance > 0.0) files.push_back({stem + ".waypoints.csv", "waypoints"});
  files.push_back({stem + ".json", "sidecar"});
  return files;
}

void checkJobOutputs(const std::vector<BatchJob>& jobs) {
  struct Input {
    const BatchJob* job;
    std::string role, path, normalised;
    FileId id;
  };
  std::vector<Input> inputs;
  for (const BatchJob& job : jobs) {
    inputs.push_back({&job, "input", job.input, normalisedInput(job.input), fileId(job.input)});
    if (!job.urdf.empty()) {
      inputs.push_back({&job, "URDF", job.urdf, normalisedInput(job.urdf), fileId(job.urdf)});
    }
  }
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
      const FileId id = fileId(file.path);
      for (const Input& in : inputs) {
        if (key == in.normalised ||
            (id.exists && in.id.exists && id.dev == in.id.dev && id.ino == in.id.ino)) {
          throw std::runtime_error(describe(here) + " is the " + in.role + " of " + in.job->where +
                                   " (" + shownPath(in.path) +
                                   "): writing it would destroy that input; choose another output");
        }
      }
    }
  }
}

}  // namespace haptictwin::app
