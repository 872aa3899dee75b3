// haptictwin-batch: offline trajectory generation for many jobs at once (docs/batch.md). Jobs come
// from a manifest (--manifest) or from flags (one job); they run on N threads, or a shard of them
// (--shard i/N) for a cluster job array. Exit code 1 when any job failed, each failure named.
// --list prints the jobs, --report writes a run's report, --skip-done resumes, --merge-reports
// merges the shards' reports (docs/batch.md, "Reports, merging and resuming").
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <filesystem>
#include <iostream>
#include <thread>

#include "batch_job.hpp"
#include "batch_manifest.hpp"
#include "batch_merge.hpp"
#include "batch_outputs.hpp"
#include "batch_run_command.hpp"
#include "batch_table.hpp"
#include "command_line.hpp"
#include "haptictwin/io/quote_input.hpp"
#include "option_ranges.hpp"

namespace po = boost::program_options;
using namespace haptictwin::app;

namespace {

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
  BatchRun batch;
  batch.manifest = manifest;
  batch.jobs = std::move(jobs);
  batch.shard = my_shard;
  batch.threads = threads;
  batch.report = report;
  batch.skip_done = skip_done;
  batch.progress_bar = ::isatty(2) != 0;
  return runBatchCommand(batch, std::cout, std::cerr);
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
