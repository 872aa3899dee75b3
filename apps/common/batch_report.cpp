#include "batch_report.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "batch_manifest.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "haptictwin/util/sha256.hpp"
#include "json_file.hpp"
#include "option_ranges.hpp"

namespace haptictwin::app {
namespace {

// "<size>:<bytes>;": no text of one field can pass for two.
void addField(Sha256& hash, const std::string& text) {
  const std::string size = std::to_string(text.size()) + ":";
  hash.update(size.data(), size.size());
  hash.update(text.data(), text.size());
  hash.update(";", 1);
}

// The checked reading of one report: every message names the file and the field.
class ReportReader {
 public:
  explicit ReportReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw std::runtime_error(shownPath(path_) + ": field '" + field + "': " + problem +
                             " (haptictwin-batch --report never writes this: an edited or "
                             "damaged report; run its shard again)");
  }
  const Json& member(const Json& object, const std::string& prefix, const char* key) const {
    const auto at = object.find(key);
    if (at == object.end()) fail(prefix + key, "missing");
    return *at;
  }
  std::string text(const Json& object, const std::string& prefix, const char* key) const {
    const Json& v = member(object, prefix, key);
    if (!v.is_string())
      fail(prefix + key, std::string("expected a string, found ") + v.type_name());
    return v.get<std::string>();
  }
  std::uint64_t count(const Json& object, const std::string& prefix, const char* key,
                      std::uint64_t max) const {
    const Json& v = member(object, prefix, key);
    if (!v.is_number_unsigned()) {
      fail(prefix + key, "expected a whole number >= 0, found " + v.dump());
    }
    const auto n = v.get<std::uint64_t>();
    if (n > max) fail(prefix + key, std::to_string(n) + " is more than " + std::to_string(max));
    return n;
  }
  double seconds(const Json& object, const std::string& prefix, const char* key) const {
    const Json& v = member(object, prefix, key);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0) {
      fail(prefix + key, "expected a duration >= 0 s, found " + v.dump());
    }
    return v.get<double>();
  }
  bool flag(const Json& object, const std::string& prefix, const char* key) const {
    const Json& v = member(object, prefix, key);
    if (!v.is_boolean())
      fail(prefix + key, std::string("expected true or false, found ") + v.dump());
    return v.get<bool>();
  }

 private:
  std::string path_;
};

// Outputs of one job: the trajectory, the waypoints and the sidecar.
constexpr std::size_t kMaxJobOutputs = 3;

}  // namespace

std::string jobsDigest(const std::vector<BatchJob>& jobs) {
  Sha256 hash;
  addField(hash, "haptictwin-batch jobs 1");
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    addField(hash, std::to_string(j));
    addField(hash, jobs[j].name);
    addField(hash, jobs[j].output);
    addField(hash, std::to_string(jobs[j].settings.size()));
    for (const auto& [key, value] : jobs[j].settings) {  // a std::map: sorted by key
      addField(hash, key);
      addField(hash, value);
    }
  }
  return hash.finishHex();
}

ShardReport reportHeader(const std::string& manifest, const std::vector<BatchJob>& jobs) {
  ShardReport r;
  r.manifest = manifest;
  if (!manifest.empty()) r.manifest_sha256 = sha256HexOfFile(manifest);
  r.jobs_sha256 = jobsDigest(jobs);
  r.jobs = jobs.size();
  return r;
}

ReportResult reportResult(std::size_t index, const BatchJob& job, const JobResult& result) {
  ReportResult r;
  r.index = index;
  r.name = job.name;
  r.defined_at = job.where;
  r.status = result.done ? "done" : result.ok ? "ok" : "failed";
  r.error = result.ok ? "" : result.error;
  r.steps = result.steps;
  r.simulated_s = result.simulated_s;
  r.wall_s = result.wall_s;
  r.limits_hit = result.limits_hit;
  r.refused_steps = result.refused_steps;
  r.outputs = result.outputs;
  r.output_sha256 = result.output_sha256;
  return r;
}

Json toJson(const ReportResult& r) {
  Json j = {
      {"index", r.index}, {"name", r.name}, {"defined_at", r.defined_at}, {"status", r.status}};
  if (r.status == "failed") j["error"] = r.error;
  j.update({{"steps", r.steps},
            {"simulated_s", r.simulated_s},
            {"wall_s", r.wall_s},
            {"limits_hit", r.limits_hit},
            {"refused_steps", r.refused_steps},
            {"outputs", r.outputs},
            {"output_sha256", r.output_sha256}});
  return j;
}

Json toJson(const ShardReport& r) {
  Json results = Json::array();
  for (const ReportResult& x : r.results) results.push_back(toJson(x));
  return {{"format", kReportFormat},
          {"version", kReportVersion},
          {"manifest", r.manifest},
          {"manifest_sha256", r.manifest_sha256},
          {"jobs_sha256", r.jobs_sha256},
          {"jobs", r.jobs},
          {"shard", {{"index", r.shard_index}, {"count", r.shard_count}}},
          {"threads", r.threads},
          {"skip_done", r.skip_done},
          {"wall_s", r.wall_s},
          {"results", std::move(results)}};
}

void publishReport(StagedFile& file, const Json& report) {
  writeJson(file.stream(), report);
  file.finish();
  file.publish();
}

ShardReport readShardReport(const std::string& path) {
  const Json json = readJsonFile(path, kMaxReportBytes, "a batch report");
  const std::string hint = ": point --merge-reports at the directory of --report files";
  if (!json.is_object() || !json.contains("format")) {
    throw std::runtime_error(shownPath(path) + ": not a haptictwin-batch report (no 'format' key)" +
                             hint);
  }
  const ReportReader read(path);
  const std::string format = read.text(json, "", "format");
  if (format == kMergedReportFormat) {
    throw std::runtime_error(shownPath(path) +
                             ": a merged report, not a shard's: write the merged report "
                             "outside the directories merged");
  }
  if (format != kReportFormat) {
    throw std::runtime_error(shownPath(path) + ": format " + quoteInput(format) +
                             ", not a haptictwin-batch report" + hint);
  }
  if (read.count(json, "", "version", UINT64_MAX) != kReportVersion) {
    read.fail("version", json["version"].dump() +
                             " is not a version this haptictwin-batch reads (" +
                             std::to_string(kReportVersion) + ")");
  }
  ShardReport r;
  r.manifest = read.text(json, "", "manifest");
  r.manifest_sha256 = read.text(json, "", "manifest_sha256");
  r.jobs_sha256 = read.text(json, "", "jobs_sha256");
  r.jobs = read.count(json, "", "jobs", kMaxManifestJobs);
  const Json& shard = read.member(json, "", "shard");
  if (!shard.is_object()) read.fail("shard", "expected an object {\"index\": i, \"count\": N}");
  r.shard_count = static_cast<unsigned>(read.count(shard, "shard.", "count", kMaxShards));
  if (r.shard_count == 0) read.fail("shard.count", "0 shards");
  r.shard_index = static_cast<unsigned>(read.count(shard, "shard.", "index", r.shard_count - 1));
  r.threads = static_cast<unsigned>(read.count(json, "", "threads", kMaxThreads));
  r.skip_done = read.flag(json, "", "skip_done");
  r.wall_s = read.seconds(json, "", "wall_s");
  const Json& results = read.member(json, "", "results");
  if (!results.is_array()) read.fail("results", "expected an array");
  if (results.size() > r.jobs) {
    read.fail("results",
              std::to_string(results.size()) + " results for " + std::to_string(r.jobs) + " jobs");
  }
  std::set<std::size_t> seen;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const std::string at = "results[" + std::to_string(k) + "]";
    const Json& x = results[k];
    if (!x.is_object()) read.fail(at, "expected an object");
    const std::string p = at + ".";
    ReportResult res;
    if (r.jobs == 0) read.fail(p + "index", "a result in a report of 0 jobs");
    res.index = read.count(x, p, "index", r.jobs - 1);
    if (res.index % r.shard_count != r.shard_index) {
      read.fail(p + "index", "job " + std::to_string(res.index) + " is not in shard " +
                                 std::to_string(r.shard_index) + "/" +
                                 std::to_string(r.shard_count));
    }
    if (!seen.insert(res.index).second) {
      read.fail(p + "index", "job " + std::to_string(res.index) + " is reported twice");
    }
    res.name = read.text(x, p, "name");
    res.defined_at = read.text(x, p, "defined_at");
    res.status = read.text(x, p, "status");
    if (res.status != "ok" && res.status != "failed" && res.status != "done") {
      read.fail(p + "status", quoteInput(res.status) + " is not one of ok, failed, done");
    }
    if (res.status == "failed") res.error = read.text(x, p, "error");
    res.steps = read.count(x, p, "steps", UINT64_MAX);
    res.simulated_s = read.seconds(x, p, "simulated_s");
    res.wall_s = read.seconds(x, p, "wall_s");
    res.limits_hit = read.text(x, p, "limits_hit");
    res.refused_steps = read.count(x, p, "refused_steps", UINT64_MAX);
    const Json& outputs = read.member(x, p, "outputs");
    if (!outputs.is_array() || outputs.size() > kMaxJobOutputs) {
      read.fail(p + "outputs",
                "expected an array of at most " + std::to_string(kMaxJobOutputs) + " paths");
    }
    for (const Json& o : outputs) {
      if (!o.is_string()) read.fail(p + "outputs", "expected an array of strings");
      res.outputs.push_back(o.get<std::string>());
    }
    res.output_sha256 = read.text(x, p, "output_sha256");
    r.results.push_back(std::move(res));
  }
  return r;
}

}  // namespace haptictwin::app
