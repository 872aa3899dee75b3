// Throughput of batch trajectory generation (haptictwin-batch), Google Benchmark: simulated
// seconds per wall-clock second per thread, on the Panda with joint limits engaged (a constant
// push holds joints 2 and 4 on their upper limits after about 1.5 s), at dt = 1 ms, for both
// engines. Each benchmark thread runs its own job, as the batch tool's workers do.
//
// Counters, per thread (each thread's own jobs; the total of 2 threads is twice it):
// sim_s_per_s, simulated s per wall s; sim_s_per_cpu_s, per s of the thread's CPU time (what a
// core gives when the machine is shared); engine_share, the CPU time of the same job's steps
// alone (the twin built as the job builds it, stepped with the same push, no recording, no
// output) over the job's CPU time, measured in each iteration right after the job.
#include <benchmark/benchmark.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "app_options.hpp"
#include "batch_job.hpp"
#include "haptictwin/io/timed_csv.hpp"

namespace {

const haptictwin::Vector6d kPush = (haptictwin::Vector6d() << 40, 0, -40, 0, 3, 0).finished();

std::string pushLog() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("haptictwin-bench-push-" + std::to_string(::getpid()) + ".csv"))
                              .string();
    std::vector<haptictwin::TimedRow> rows(1);
    for (int i = 0; i < 6; ++i) rows[0].values[static_cast<std::size_t>(i)] = kPush[i];  // held
    rows.push_back(rows[0]);
    rows[1].time_s = 10.0;
    haptictwin::writeWrenchLogCsv(p, rows);
    return p;
  }();
  return path;
}

// The calling thread's CPU time (s).
double threadCpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU time (s) of the job's steps alone: its twin stepped `steps` times with the push.
double engineStepsCpu_s(const haptictwin::app::BatchJob& job, std::uint64_t steps) {
  haptictwin::app::BuiltTwin built = haptictwin::app::makeTwin(job.twin, job.dt_s, "dt", "");
  const double start = threadCpu_s();
  for (std::uint64_t k = 0; k < steps; ++k) built.twin.step(job.dt_s, kPush);
  benchmark::DoNotOptimize(built.twin.getQ().data());
  return threadCpu_s() - start;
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
  job.output_every = static_cast<std::size_t>(state.range(0));
  double simulated = 0.0, job_s = 0.0, job_cpu_s = 0.0, engine_cpu_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = threadCpu_s();
    const haptictwin::app::JobResult r = haptictwin::app::runBatchJob(job, nullptr);
    job_cpu_s += threadCpu_s() - cpu_start;
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!r.ok) {
      state.SkipWithError(r.error.c_str());
      break;
    }
    state.SetIterationTime(wall_s);
    simulated += r.simulated_s;
    job_s += wall_s;
    engine_cpu_s += engineStepsCpu_s(job, r.steps);
  }
  using benchmark::Counter;
  state.counters["sim_s_per_s"] = Counter(simulated / job_s, Counter::kAvgThreads);
  state.counters["sim_s_per_cpu_s"] = Counter(simulated / job_cpu_s, Counter::kAvgThreads);
  state.counters["engine_share"] = Counter(engine_cpu_s / job_cpu_s, Counter::kAvgThreads);
}

BENCHMARK_CAPTURE(BM_BatchJobPandaLimitsEngaged, simbody, "simbody")
    ->ArgName("output_every")
    ->Arg(1)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Threads(1)
    ->Threads(2);
BENCHMARK_CAPTURE(BM_BatchJobPandaLimitsEngaged, reference, "reference")
    ->ArgName("output_every")
    ->Arg(1)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Threads(1)
    ->Threads(2);

}  // namespace

BENCHMARK_MAIN();
