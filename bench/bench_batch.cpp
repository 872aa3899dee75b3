// Throughput of batch trajectory generation (haptictwin-batch), Google Benchmark: simulated
// seconds per wall-clock second per thread, on the Panda with joint limits engaged (a constant
// push holds joints 2 and 4 on their upper limits after about 1.5 s), at dt = 1 ms, for both
// engines. Each benchmark thread runs its own job, as the batch tool's workers do.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "batch_job.hpp"
#include "haptictwin/io/timed_csv.hpp"

namespace {

std::string pushLog() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("haptictwin-bench-push-" + std::to_string(::getpid()) + ".csv"))
                              .string();
    std::vector<haptictwin::TimedRow> rows(1);
    rows[0].values = {40, 0, -40, 0, 3, 0};  // held for the whole job
    rows.push_back(rows[0]);
    rows[1].time_s = 10.0;
    haptictwin::writeWrenchLogCsv(p, rows);
    return p;
  }();
  return path;
}

void BM_BatchJobPandaLimitsEngaged(benchmark::State& state, const char* engine) {
  haptictwin::app::BatchJob job;
  job.name = "bench";
  job.where = "bench";
  job.input = pushLog();
  job.twin.engine = haptictwin::parseEngineKind(engine);
  job.output = (std::filesystem::temp_directory_path() /
                ("haptictwin-bench-out-" + std::to_string(::getpid()) + "-" +
                 std::to_string(state.thread_index()) + ".csv"))
                   .string();
  double simulated = 0.0;
  for (auto _ : state) {
    const haptictwin::app::JobResult r = haptictwin::app::runBatchJob(job, nullptr);
    if (!r.ok) state.SkipWithError(r.error.c_str());
    simulated += r.simulated_s;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_BatchJobPandaLimitsEngaged, simbody, "simbody")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Threads(1)
    ->Threads(2);
BENCHMARK_CAPTURE(BM_BatchJobPandaLimitsEngaged, reference, "reference")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Threads(1)
    ->Threads(2);

}  // namespace

BENCHMARK_MAIN();
