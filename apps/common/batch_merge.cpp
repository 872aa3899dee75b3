#include "batch_merge.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>

#include "batch_manifest.hpp"
#include "batch_outputs.hpp"
#include "batch_table.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "job_done.hpp"

namespace haptictwin::app {
namespace {

namespace fs = std::filesystem;

const char* const kStatuses[] = {"ok", "failed", "unreported", "absent", "mismatch"};

std::string shardText(unsigned i, unsigned n) {
  return std::to_string(i) + "/" + std::to_string(n);
}

// The status of a job reported ok or done, from its outputs as they are now: ok when they are
// complete and describe it (checkJobDone, as --skip-done decides) and its CSV is the one the
// report names (output_sha256).
void checkOutputsNow(const BatchJob& job, const ReportResult& reported, FileHashes& hashes,
                     MergedJob& m) {
  const DoneCheck now = checkJobDone(job, hashes);
  if (!now.missing.empty()) {  // whatever else differs: a file of the job is not there
    m.status = "absent";
    m.reason = absentReason(now);
    return;
  }
  if (!now.done) {
    m.status = now.absent ? "absent" : "mismatch";
    m.reason = now.why;
    return;
  }
  if (now.result.output_sha256 != reported.output_sha256) {
    m.status = "mismatch";
    m.reason = "its CSV " + shownPath(job.output) +
               " is not the one this report ran (its sha256 is not the report's output_sha256)";
    return;
  }
  m.status = "ok";
}

}  // namespace

std::vector<std::string> reportFilesIn(const std::vector<std::string>& dirs) {
  std::vector<std::string> files;
  std::set<std::string> seen;
  for (const std::string& dir : dirs) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      throw std::runtime_error("--merge-reports " + shownPath(dir) +
                               ": not a directory (it takes the directories the --report files "
                               "were written to)");
    }
    std::vector<std::string> here;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() != ".json" || !it->is_regular_file(ec)) continue;
      if (files.size() + here.size() >= kMaxReportFiles) {
        throw std::runtime_error("--merge-reports " + shownPath(dir) + ": more than " +
                                 std::to_string(kMaxReportFiles) +
                                 " .json files in the directories merged (docs/limits.md): "
                                 "write fewer, larger shards' reports");
      }
      here.push_back(it->path().string());
    }
    if (ec) {
      throw std::runtime_error("--merge-reports " + shownPath(dir) + ": cannot list it (" +
                               ec.message() + ")");
    }
    std::sort(here.begin(), here.end());
    for (std::string& f : here) {
      if (seen.insert(normalisedInput(f)).second) files.push_back(std::move(f));
    }
  }
  return files;
}

MergeResult mergeReports(const std::string& manifest, const std::vector<BatchJob>& jobs,
                         const std::vector<std::string>& files) {
  MergeResult m;
  m.header = reportHeader(manifest, jobs);
  m.report_files = files;
  if (files.empty()) {
    throw std::runtime_error(
        "--merge-reports: no .json file in the directories given: point --merge-reports at the "
        "directory of --report files");
  }
  std::map<unsigned, std::pair<std::string, ShardReport>> by_shard;
  std::string first_file;
  for (const std::string& file : files) {
    ShardReport r = readShardReport(file);
    const std::string named = shownPath(file);
    if (r.manifest_sha256 != m.header.manifest_sha256) {
      throw std::runtime_error(named + ": a report of another manifest: its manifest_sha256 is " +
                               quoteInput(r.manifest_sha256) + ", " + shownPath(manifest) +
                               "'s is " + m.header.manifest_sha256 +
                               " now (merge with the manifest the shards ran)");
    }
    if (r.jobs != jobs.size()) {
      throw std::runtime_error(named + ": a report of " + std::to_string(r.jobs) + " jobs; " +
                               shownPath(manifest) + " expands to " + std::to_string(jobs.size()) +
                               " now");
    }
    if (r.jobs_sha256 != m.header.jobs_sha256) {
      throw std::runtime_error(named + ": a report of another expansion of " + shownPath(manifest) +
                               ": its jobs_sha256 differs (the jobs' names, outputs or settings, "
                               "or the files a glob matches, changed since the run)");
    }
    if (m.shard_count == 0) {
      m.shard_count = r.shard_count;
      first_file = file;
    } else if (r.shard_count != m.shard_count) {
      throw std::runtime_error(
          named + " reports shard " + shardText(r.shard_index, r.shard_count) + " and " +
          shownPath(first_file) + " a shard of " + std::to_string(m.shard_count) +
          ": reports of different shard counts (merge the reports of one --shard i/N array)");
    }
    const std::size_t expected = selectShard(jobs.size(), r.shard_index, r.shard_count).size();
    if (r.results.size() != expected) {
      throw std::runtime_error(named + ": field 'results': " + std::to_string(r.results.size()) +
                               " results for the " + std::to_string(expected) + " jobs of shard " +
                               shardText(r.shard_index, r.shard_count) +
                               " (an edited or damaged report; run its shard again)");
    }
    for (std::size_t k = 0; k < r.results.size(); ++k) {
      if (r.results[k].name != jobs[r.results[k].index].name) {
        throw std::runtime_error(named + ": field 'results[" + std::to_string(k) +
                                 "].name': " + shownInput(r.results[k].name) + " is not job " +
                                 std::to_string(r.results[k].index) + "'s name " +
                                 shownInput(jobs[r.results[k].index].name));
      }
    }
    const unsigned index = r.shard_index;
    const auto [at, fresh] = by_shard.emplace(index, std::make_pair(file, std::move(r)));
    if (!fresh) {
      throw std::runtime_error(shownPath(at->second.first) + " and " + named +
                               " both report shard " + shardText(index, m.shard_count) +
                               ": keep one of them (the later run's)");
    }
  }
  for (unsigned s = 0; s < m.shard_count; ++s) {
    (by_shard.count(s) ? m.reported : m.missing).push_back(s);
  }
  for (const char* s : kStatuses) m.counts[s] = 0;
  m.jobs.resize(jobs.size());
  FileHashes hashes;
  for (const auto& [shard, entry] : by_shard) {
    for (const ReportResult& r : entry.second.results) {
      MergedJob& job = m.jobs[r.index];
      job.reported = true;
      job.result = r;
      if (r.status == "failed") {
        job.status = "failed";
        job.reason = r.error;
      } else {
        checkOutputsNow(jobs[r.index], r, hashes, job);
      }
    }
  }
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    MergedJob& job = m.jobs[j];
    if (!job.reported) {
      job.status = "unreported";
      job.reason = "shard " + shardText(static_cast<unsigned>(j % m.shard_count), m.shard_count) +
                   " has no report";
    }
    ++m.counts[job.status];
  }
  m.complete = m.missing.empty() && m.counts["ok"] == jobs.size();
  return m;
}

Json toJson(const MergeResult& m, const std::vector<BatchJob>& jobs) {
  Json counts = Json::object();
  for (const char* s : kStatuses) counts[s] = m.counts.at(s);
  Json results = Json::array();
  for (std::size_t j = 0; j < m.jobs.size(); ++j) {
    const MergedJob& job = m.jobs[j];
    Json r;
    if (job.reported) {
      r = toJson(job.result);
      r["status"] = job.status;
    } else {
      r = {{"index", j},
           {"name", jobs[j].name},
           {"defined_at", jobs[j].where},
           {"status", job.status}};
    }
    if (!job.reason.empty()) r["reason"] = job.reason;
    results.push_back(std::move(r));
  }
  return {{"format", kMergedReportFormat},
          {"version", kReportVersion},
          {"manifest", m.header.manifest},
          {"manifest_sha256", m.header.manifest_sha256},
          {"jobs_sha256", m.header.jobs_sha256},
          {"jobs", m.header.jobs},
          {"shards", {{"count", m.shard_count}, {"reported", m.reported}, {"missing", m.missing}}},
          {"complete", m.complete},
          {"counts", std::move(counts)},
          {"results", std::move(results)}};
}

void printMerge(const MergeResult& m, const std::vector<BatchJob>& jobs, std::ostream& out,
                std::ostream& err) {
  std::vector<TableRow> rows;
  std::set<unsigned> to_rerun;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const MergedJob& job = m.jobs[j];
    TableRow row;
    row.name = jobs[j].name;
    row.status = job.status == "failed" ? "FAILED" : job.status;  // as a run's table shows it
    if (job.reported) {
      row.steps = job.result.steps;
      row.simulated_s = job.result.simulated_s;
      row.wall_s = job.result.wall_s;
    }
    row.detail = job.status == "ok" ? job.result.limits_hit : job.reason;
    rows.push_back(std::move(row));
    if (job.status != "ok" && job.reported) {
      err << job.status << ": " << jobs[j].where << ": " << job.reason << "\n";
      to_rerun.insert(static_cast<unsigned>(j % m.shard_count));
    }
  }
  printJobTable(out, rows);
  out << m.counts.at("ok") << " of " << jobs.size() << " jobs ok; " << m.reported.size() << " of "
      << m.shard_count << " shards reported";
  if (!m.missing.empty()) {
    out << " (missing: ";
    for (std::size_t k = 0; k < m.missing.size(); ++k) out << (k ? ", " : "") << m.missing[k];
    out << ")";
  }
  out << "\n";
  for (const unsigned s : m.missing) {
    err << "missing: shard " << shardText(s, m.shard_count)
        << " has no report: run it (again) with --shard " << shardText(s, m.shard_count)
        << " --skip-done\n";
  }
  for (const unsigned s : to_rerun) {
    err << "re-run: shard " << shardText(s, m.shard_count) << " with --shard "
        << shardText(s, m.shard_count)
        << " --skip-done (runs only its jobs that are not complete)\n";
  }
}

int mergeCommand(const std::string& manifest, const std::vector<std::string>& dirs,
                 const std::string& report, std::ostream& out, std::ostream& err) {
  const std::vector<BatchJob> jobs = readManifest(manifest);
  const std::vector<std::string> files = reportFilesIn(dirs);
  std::unique_ptr<StagedFile> staged;
  if (!report.empty()) {  // staged first: an unwritable path fails before the merge
    std::vector<std::pair<std::string, std::string>> inputs = {{manifest, "manifest"}};
    for (const std::string& f : files) inputs.emplace_back(f, "report merged");
    checkRunOutput("--report", report, jobs, inputs);
    staged = std::make_unique<StagedFile>(report);
  }
  const MergeResult merge = mergeReports(manifest, jobs, files);
  printMerge(merge, jobs, out, err);
  if (staged) publishReport(*staged, toJson(merge, jobs));
  return merge.complete ? 0 : 1;
}

}  // namespace haptictwin::app
