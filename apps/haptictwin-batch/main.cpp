// haptictwin-batch: offline trajectory generation for many jobs at once (docs/batch.md). Jobs come
// from a manifest (--manifest) or from flags (one job); they run on N threads, or a shard of them
// (--shard i/N) for a cluster job array. Exit code 1 when any job failed, each failure named.
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <optional>
#include <thread>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "batch_outputs.hpp"
#include "command_line.hpp"
#include "haptictwin/io/quote_input.hpp"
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

int run(int argc, char** argv) {
  std::string manifest, shard = "0/1";
  unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, kMaxThreads);
  po::options_description general("Batch");
  general.add_options()("help,h", "print this help")(
      "manifest", po::value(&manifest),
      "manifest file: one [job name] section per job (docs/batch.md)")(
      "threads,j", countOption(threads, "threads", 1, kMaxThreads),
      ("worker threads, 1 to " + std::to_string(kMaxThreads) + " (default: all cores)").c_str())(
      "shard", po::value(&shard)->default_value(shard),
      "run only jobs i, i+N, i+2N, ... of the manifest (i/N, 0 <= i < N), for job arrays");
  po::options_description job_opts = describeBatchJobFlags();
  po::options_description all;
  all.add(general).add(job_opts);
  po::variables_map vm;
  parseCommandLine(argc, argv, all, vm);
  notifyOptions(all, vm, {});
  if (vm.count("help")) {
    std::cout << "Usage: haptictwin-batch --manifest jobs.ini [--threads N] [--shard i/N]\n"
                 "       haptictwin-batch --input log.csv --output out.csv [job keys...]\n\n"
              << general << "\n"
              << job_opts;
    return 0;
  }
  const Shard my_shard = parseShard(shard);
  const unsigned shard_i = my_shard.index, shard_n = my_shard.count;

  std::vector<BatchJob> jobs;
  if (!manifest.empty()) {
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
  std::atomic<std::size_t> done{0};
  std::atomic<std::uint64_t> steps{0};
  std::vector<JobResult> results;
  const bool tty = ::isatty(2);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // Refused before the progress thread starts (runBatchJobs checks again, cheaply).
  checkJobOutputs(jobs);
  // Progress: a bar redrawn on a terminal, one plain line per finished job otherwise.
  std::optional<ScopedThread> progress;
  if (tty) {
    progress.emplace([&](const std::atomic<bool>& stop) {
      while (!stop.load() && done.load() < mine.size()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        const double t = elapsed(), frac = static_cast<double>(done.load()) / mine.size();
        const int width = 30, filled = static_cast<int>(frac * width);
        std::cerr << "\r[" << std::string(static_cast<size_t>(filled), '#')
                  << std::string(static_cast<size_t>(width - filled), '.') << "] " << done.load()
                  << "/" << mine.size() << " jobs, " << std::fixed << std::setprecision(0)
                  << static_cast<double>(steps.load()) / std::max(t, 1e-9) << " steps/s, ETA "
                  << (frac > 0 ? formatDuration(t / frac - t) : std::string("--:--")) << "   "
                  << std::flush;
      }
      std::cerr << "\n";
    });
  }
  results = runBatchJobs(jobs, mine, threads, &steps, [&](std::size_t j, const JobResult& r) {
    const std::size_t d = ++done;
    if (!tty) {
      std::cerr << "[" << d << "/" << mine.size() << "] " << haptictwin::shownInput(jobs[j].name)
                << ": " << (r.ok ? "ok" : "FAILED: " + r.error) << "\n";
    }
  });
  if (progress) progress->join();

  // Summary table.
  int failures = 0;
  std::cout << std::left << std::setw(24) << "job" << std::setw(8) << "status" << std::right
            << std::setw(10) << "steps" << std::setw(10) << "sim s" << std::setw(9) << "wall s"
            << "  limits hit / error\n";
  std::cout << std::fixed;
  for (std::size_t j : mine) {
    const JobResult& r = results[j];
    failures += !r.ok;
    std::cout << std::left << std::setw(24) << haptictwin::shownInput(jobs[j].name, 23)
              << std::setw(8) << (r.ok ? "ok" : "FAILED") << std::right << std::setw(10) << r.steps
              << std::setw(10) << std::setprecision(2) << r.simulated_s << std::setw(9)
              << std::setprecision(2) << r.wall_s << "  " << (r.ok ? r.limits_hit : r.error)
              << "\n";
  }
  std::cout << std::defaultfloat << mine.size() - failures << " of " << mine.size()
            << " jobs ok (shard " << shard_i << "/" << shard_n << ", " << threads << " threads), "
            << std::setprecision(3) << elapsed() << " s\n";
  for (std::size_t j : mine) {
    for (const std::string& note : results[j].notes) {
      std::cerr << "note: " << jobs[j].where << ": " << note << "\n";
    }
    if (!results[j].ok)
      std::cerr << "failed: " << jobs[j].where << ": " << results[j].error << "\n";
  }
  return failures ? 1 : 0;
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
