// haptictwin-batch: offline trajectory generation for many jobs at once (docs/batch.md). Jobs come
// from a manifest (--manifest) or from flags (one job); they run on N threads, or a shard of them
// (--shard i/N) for a cluster job array. Exit code 1 when any job failed, each failure named.
// --list prints the jobs, --report writes a run's report, --skip-done resumes, --merge-reports
// merges the shards' reports (docs/batch.md, "Reports, merging and resuming").
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "batch_merge.hpp"
#include "batch_outputs.hpp"
#include "batch_report.hpp"
#include "batch_table.hpp"
#include "command_line.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "job_done.hpp"
#include "option_ranges.hpp"

namespace po = boost::program_options;
using namespace haptictwin::app;

namespace {

std::string formatDuration(double s) {
  char buf[32];
  const int total = static_cast<int>(s + 0.5);
  std::snprintf(buf, sizeof(buf), "%02d:%02d", total / 60, total % 60);
  return buf;
}

// A thread joined on every path out of its scope (an exception included): a joinable
// std::thread destroyed unjoined calls std::terminate. `stop` ends the thread's loop.
class ScopedThread {
 public:
  template <class F>
  explicit ScopedThread(F&& body) : thread_(std::forward<F>(body), std::cref(stop_)) {}
  ~ScopedThread() { join(); }
  ScopedThread(const ScopedThread&) = delete;
  ScopedThread& operator=(const ScopedThread&) = delete;
  void join() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// --merge-reports and --list take no option that would do nothing with them.
void refuseWith(const po::variables_map& vm, const std::string& mode,
                const std::vector<std::string>& keys) {
  for (const std::string& key : keys) {
    if (vm.count(key) && !vm[key].defaulted()) {
      throw CommandLineError("--" + key + " does nothing with --" + mode + ": drop one of them");
    }
  }
}

// A merged report written into a DIR merged would be read, and refused, by every later merge of
// that DIR: refused before anything is read.
void refuseReportInMergedDirs(const std::string& report, const std::vector<std::string>& dirs) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = fs::path(report).parent_path();
  const fs::path report_dir = parent.empty() ? fs::path(".") : parent;
  for (const std::string& dir : dirs) {
    if (fs::equivalent(report_dir, dir, ec)) {
      throw CommandLineError("--report " + haptictwin::shownPath(report) +
                             " is in the directory merged " + haptictwin::shownPath(dir) +
                             ": every later merge of it would read it; write it elsewhere");
    }
  }
}

int run(int argc, char** argv) {
  std::string manifest, shard = "0/1", report;
  std::vector<std::string> merge_dirs;
  unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, kMaxThreads);
  po::options_description general("Batch");
  general.add_options()("help,h", "print this help")(
      "manifest", po::value(&manifest),
      "manifest file: one [job name] section per job (docs/batch.md)")(
      "threads,j", countOption(threads, "threads", 1, kMaxThreads),
      ("worker threads, 1 to " + std::to_string(kMaxThreads) + " (default: all cores)").c_str())(
      "shard", po::value(&shard)->default_value(shard),
      "run only jobs i, i+N, i+2N, ... of the manifest (i/N, 0 <= i < N), for job arrays")(
      "list", "print the jobs (of the shard) without running them: index, name, output, where")(
      "report", po::value(&report),
      "write the run's report (JSON: every job of the shard, its status and figures) to FILE")(
      "skip-done",
      "do not run a job whose published outputs are complete and describe it (its sidecar)")(
      "merge-reports", po::value(&merge_dirs)->multitoken(),
      "merge the --report files in DIR... (with --manifest, the one the shards ran): a table "
      "and, with --report, one merged report; runs no job");
  po::options_description job_opts = describeBatchJobFlags();
  po::options_description all;
  all.add(general).add(job_opts);
  po::variables_map vm;
  parseCommandLine(argc, argv, all, vm);
  notifyOptions(all, vm, {});
  if (vm.count("help")) {
    std::cout << "Usage: haptictwin-batch --manifest jobs.ini [--threads N] [--shard i/N]\n"
                 "                        [--report FILE] [--skip-done] [--list]\n"
                 "       haptictwin-batch --input log.csv --output out.csv [job keys...]\n"
                 "       haptictwin-batch --manifest jobs.ini --merge-reports DIR... "
                 "[--report FILE]\n\n"
              << general << "\n"
              << job_opts;
    return 0;
  }
  const bool skip_done = vm.count("skip-done") > 0, list = vm.count("list") > 0;
  if (vm.count("merge-reports")) {
    if (manifest.empty()) {
      throw CommandLineError("--merge-reports needs --manifest M, the manifest the shards ran");
    }
    std::vector<std::string> refused = {"list", "skip-done", "shard", "threads"};
    const std::vector<std::string> keys = jobOptionKeys();
    refused.insert(refused.end(), keys.begin(), keys.end());
    refuseWith(vm, "merge-reports", refused);
    if (!report.empty()) refuseReportInMergedDirs(report, merge_dirs);
    return mergeCommand(manifest, merge_dirs, report, std::cout, std::cerr);
  }
  if (list) refuseWith(vm, "list", {"report", "skip-done", "threads"});
  const Shard my_shard = parseShard(shard);
  const unsigned shard_i = my_shard.index, shard_n = my_shard.count;

  std::vector<BatchJob> jobs;
  if (!manifest.empty()) {
    // A job key beside a manifest would be silently ignored: the manifest sets every job's keys.
    for (const std::string& key : jobOptionKeys()) {
      if (vm.count(key) && !vm[key].defaulted()) {
        throw CommandLineError("--" + key + " does nothing with --manifest: a manifest's jobs " +
                               "take their keys from the manifest (write " + key +
                               " = ... in its sections), or run one job from flags without "
                               "--manifest");
      }
    }
    jobs = readManifest(manifest);
  } else {
    BatchJob job;
    job.where = "command line";
    checkOptions([&] {
      for (const std::string& key : jobOptionKeys()) {
        if (vm.count(key)) setJobOption(job, key, vm[key].as<std::string>(), "--" + key);
      }
      haptictwin::checkControlPeriod(job.dt_s, job.twin.params.max_dt_s, "--dt");  // as typed
    });
    if (job.name.empty()) job.name = job.output;
    checkJob(job);
    jobs.push_back(job);
  }
  const std::vector<std::size_t> mine = selectShard(jobs.size(), shard_i, shard_n);
  if (list) {  // the same checks as a run, nothing created
    checkJobOutputs(jobs, OutputDirectories::kLeave);
    printJobList(std::cout, jobs, mine);
    return 0;
  }
  ShardReport shard_report = reportHeader(manifest, jobs);
  std::atomic<std::size_t> done{0};
  std::atomic<std::uint64_t> steps{0};
  const bool tty = ::isatty(2);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // Refused before the progress thread starts (runBatchJobs checks again, cheaply).
  checkJobOutputs(jobs);
  // The report is staged now: an unwritable path fails before any job runs.
  std::unique_ptr<haptictwin::StagedFile> staged_report;
  if (!report.empty()) {
    checkRunOutput("--report", report, jobs, {{manifest, "manifest"}});
    for (const std::string& gone : haptictwin::removeDeadPartials(report)) {  // as jobs' outputs
      std::cerr << "note: --report: removed " << gone
                << ", left by a process that is no longer running\n";
    }
    staged_report = std::make_unique<haptictwin::StagedFile>(report);
  }
  std::vector<JobResult> results(jobs.size());
  const std::vector<std::size_t> to_run =
      skip_done ? jobsNotDone(jobs, mine, results, std::cerr) : mine;
  // Progress: a bar redrawn on a terminal, one plain line per finished job otherwise.
  std::optional<ScopedThread> progress;
  if (tty) {
    progress.emplace([&](const std::atomic<bool>& stop) {
      while (!stop.load() && done.load() < to_run.size()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const double t = elapsed(),
                     frac = static_cast<double>(done.load()) / static_cast<double>(to_run.size());
        const int width = 30, filled = static_cast<int>(frac * width);
        std::cerr << "\r[" << std::string(static_cast<size_t>(filled), '#')
                  << std::string(static_cast<size_t>(width - filled), '.') << "] " << done.load()
                  << "/" << to_run.size() << " jobs, " << std::fixed << std::setprecision(0)
                  << static_cast<double>(steps.load()) / std::max(t, 1e-9) << " steps/s, ETA "
                  << (frac > 0 ? formatDuration(t / frac - t) : std::string("--:--")) << "   "
                  << std::flush;
      }
      std::cerr << "\n";
    });
  }
  std::vector<JobResult> ran =
      runBatchJobs(jobs, to_run, threads, &steps, [&](std::size_t j, const JobResult& r) {
        const std::size_t d = ++done;
        if (!tty) {
          std::cerr << "[" << d << "/" << to_run.size() << "] "
                    << haptictwin::shownInput(jobs[j].name) << ": "
                    << (r.ok ? "ok" : "FAILED: " + r.error) << "\n";
        }
      });
  if (progress) progress->join();
  for (const std::size_t j : to_run) results[j] = std::move(ran[j]);

  // Summary table.
  std::size_t failures = 0;
  std::vector<TableRow> rows;
  for (std::size_t j : mine) {
    failures += !results[j].ok;
    rows.push_back(tableRow(jobs[j], results[j]));
  }
  printJobTable(std::cout, rows);
  std::cout << mine.size() - failures << " of " << mine.size() << " jobs ok";
  if (skip_done) std::cout << ", " << mine.size() - to_run.size() << " of them done before";
  std::cout << " (shard " << shard_i << "/" << shard_n << ", " << threads << " threads), "
            << std::setprecision(3) << elapsed() << " s\n";
  bool report_failed = false;
  if (staged_report) {
    shard_report.shard_index = shard_i;
    shard_report.shard_count = shard_n;
    shard_report.threads = threads;
    shard_report.skip_done = skip_done;
    shard_report.wall_s = elapsed();
    for (std::size_t j : mine) shard_report.results.push_back(reportResult(j, jobs[j], results[j]));
    // Jobs ran: a report that cannot be published fails the run with 1, not 2 ("nothing ran"),
    // so that a job-array task fails and the merge names its shard missing.
    try {
      publishReport(*staged_report, toJson(shard_report));
    } catch (const std::exception& e) {
      std::cerr << "haptictwin-batch: --report " << haptictwin::shownPath(report)
                << ": not written: " << describeFailure(e) << "\n";
      report_failed = true;
    }
  }
  for (std::size_t j : mine) {
    for (const std::string& note : results[j].notes) {
      std::cerr << "note: " << jobs[j].where << ": " << note << "\n";
    }
    if (!results[j].ok)
      std::cerr << "failed: " << jobs[j].where << ": " << results[j].error << "\n";
  }
  return failures || report_failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "haptictwin-batch: " << describeFailure(e) << "\n";
  }
  return 2;
}
