#include "batch_run_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <memory>
#include <optional>
#include <thread>

#include "batch_outputs.hpp"
#include "batch_report.hpp"
#include "batch_table.hpp"
#include "command_line.hpp"
#include "haptictwin/io/atomic_file.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "job_done.hpp"

namespace haptictwin::app {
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

}  // namespace

int runBatchCommand(const BatchRun& run, std::ostream& out, std::ostream& err) {
  const std::vector<BatchJob>& jobs = run.jobs;
  const unsigned shard_i = run.shard.index, shard_n = run.shard.count;
  const std::vector<std::size_t> mine = selectShard(jobs.size(), shard_i, shard_n);
  ShardReport shard_report = reportHeader(run.manifest, jobs);
  std::atomic<std::size_t> done{0};
  std::atomic<std::uint64_t> steps{0};
  const bool tty = run.progress_bar;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // Refused before the progress thread starts (runBatchJobs checks again, cheaply).
  checkJobOutputs(jobs);
  // The report is staged now: an unwritable path fails before any job runs.
  std::unique_ptr<StagedFile> staged_report;
  if (!run.report.empty()) {
    checkRunOutput("--report", run.report, jobs, {{run.manifest, "manifest"}});
    for (const std::string& gone : removeDeadPartials(run.report)) {  // as jobs' outputs
      err << "note: --report: removed " << gone
          << ", left by a process that is no longer running\n";
    }
    staged_report = std::make_unique<StagedFile>(run.report);
  }
  std::vector<JobResult> results(jobs.size());
  const std::vector<std::size_t> to_run =
      run.skip_done ? jobsNotDone(jobs, mine, results, err) : mine;
  // Progress: a bar redrawn on a terminal, one plain line per finished job otherwise.
  std::optional<ScopedThread> progress;
  if (tty) {
    progress.emplace([&](const std::atomic<bool>& stop) {
      while (!stop.load() && done.load() < to_run.size()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const double t = elapsed(),
                     frac = static_cast<double>(done.load()) / static_cast<double>(to_run.size());
        const int width = 30, filled = static_cast<int>(frac * width);
        err << "\r[" << std::string(static_cast<size_t>(filled), '#')
            << std::string(static_cast<size_t>(width - filled), '.') << "] " << done.load() << "/"
            << to_run.size() << " jobs, " << std::fixed << std::setprecision(0)
            << static_cast<double>(steps.load()) / std::max(t, 1e-9) << " steps/s, ETA "
            << (frac > 0 ? formatDuration(t / frac - t) : std::string("--:--")) << "   "
            << std::flush;
      }
      err << "\n";
    });
  }
  std::vector<JobResult> ran =
      runBatchJobs(jobs, to_run, run.threads, &steps, [&](std::size_t j, const JobResult& r) {
        const std::size_t d = ++done;
        if (!tty) {
          err << "[" << d << "/" << to_run.size() << "] " << shownInput(jobs[j].name) << ": "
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
  printJobTable(out, rows);
  out << mine.size() - failures << " of " << mine.size() << " jobs ok";
  if (run.skip_done) out << ", " << mine.size() - to_run.size() << " of them done before";
  out << " (shard " << shard_i << "/" << shard_n << ", " << run.threads << " threads), "
      << std::setprecision(3) << elapsed() << " s\n";
  bool report_failed = false;
  if (staged_report) {
    shard_report.shard_index = shard_i;
    shard_report.shard_count = shard_n;
    shard_report.threads = run.threads;
    shard_report.skip_done = run.skip_done;
    shard_report.wall_s = elapsed();
    for (std::size_t j : mine) shard_report.results.push_back(reportResult(j, jobs[j], results[j]));
    // Jobs ran: a report that cannot be published fails the run with 1, not 2 ("nothing ran"),
    // so that a job-array task fails and the merge names its shard missing.
    try {
      publishReport(*staged_report, toJson(shard_report));
    } catch (const std::exception& e) {
      err << "haptictwin-batch: --report " << shownPath(run.report)
          << ": not written: " << describeFailure(e) << "\n";
      report_failed = true;
    }
  }
  for (std::size_t j : mine) {
    for (const std::string& note : results[j].notes) {
      err << "note: " << jobs[j].where << ": " << note << "\n";
    }
    if (!results[j].ok) err << "failed: " << jobs[j].where << ": " << results[j].error << "\n";
  }
  return failures || report_failed ? 1 : 0;
}

}  // namespace haptictwin::app
