// Timing of the real-time node's loop (Google Benchmark, one long iteration): the node at
// 1 kHz on its own SCHED_FIFO thread (when permitted) against the in-process simulated haptic
// robot, Panda twin on the Simbody engine, recording through the ring to a writer thread, for
// HAPTICTWIN_JITTER_SECONDS (default 60) of rendering. Reported counters (us): period jitter
// |wake_k - wake_{k-1} - period|, wake-up latency (wake - deadline) and work per cycle, at
// p50 / p99 / p99.9 / max, and the deadline misses. HAPTICTWIN_SPIN_S sets the busy-wait before
// each deadline (s; default the node's 0.2 ms, 0: sleep only).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/node/haptic_node.hpp"
#include "haptictwin/node/periodic_clock.hpp"
#include "haptictwin/node/session_writer.hpp"
#include "haptictwin/node/simulated_haptic_device.hpp"

namespace {

using namespace haptictwin;

double seconds() {
  const char* s = std::getenv("HAPTICTWIN_JITTER_SECONDS");
  return s ? std::atof(s) : 60.0;
}

// HAPTICTWIN_SPIN_S overrides the node's default busy-wait before each deadline (s).
double spin() {
  const char* s = std::getenv("HAPTICTWIN_SPIN_S");
  return s ? std::atof(s) : NodeParameters{}.spin_s;
}

void report(benchmark::State& state, const char* name, const DurationHistogram& h) {
  const std::string n(name);
  state.counters[n + "_p50_us"] = static_cast<double>(h.calcPercentile_ns(0.5)) * 1e-3;
  state.counters[n + "_p99_us"] = static_cast<double>(h.calcPercentile_ns(0.99)) * 1e-3;
  state.counters[n + "_p999_us"] = static_cast<double>(h.calcPercentile_ns(0.999)) * 1e-3;
  state.counters[n + "_max_us"] = static_cast<double>(h.getMax_ns()) * 1e-3;
}

void BM_NodeLoop1kHzPanda(benchmark::State& state) {
  auto model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
  for (auto _ : state) {
    Twin twin(model, TwinParameters{}, TwinPlacement{},
              getHomeConfiguration(getBuiltinModel("panda"), *model));
    // The hand moves the handle around for the whole run (smooth random motion, 10 cm).
    SimulatedHapticDevice device(SimulatedStation(
        HapticRobotParameters{}, OperatorParameters{},
        OperatorTarget::randomMotion(Eigen::Isometry3d::Identity(), 0.1, 0.2, 0.5, 3), 1e-3,
        twin.getX_HF_setpoint()));
    const std::string stem =
        (std::filesystem::temp_directory_path() / "haptictwin-bench-node").string();
    SessionWriter writer(twin, stem + ".csv", stem + ".wrench.csv", 1e-3, 1 << 16);
    NodeParameters params;
    params.spin_s = spin();
    HapticNode node(twin, device, params, &writer.getRing());
    CycleStats stats(1'000'000);
    RealtimeStatus rt;
    writer.start();
    std::atomic<bool> stop{false};
    std::thread loop([&] {
      rt = enableRealtime(80, true);
      runRealtime(node, stop, seconds(), stats);
    });
    loop.join();
    writer.finish();
    state.SetIterationTime(static_cast<double>(stats.getNumCycles()) * 1e-3);
    report(state, "jitter", stats.getPeriodJitter());
    report(state, "wake", stats.getWakeLatency());
    report(state, "work", stats.getWorkTime());
    state.counters["cycles"] = static_cast<double>(stats.getNumCycles());
    state.counters["deadline_misses"] = static_cast<double>(stats.getNumDeadlineMisses());
    state.counters["sched_fifo"] = rt.fifo ? 1 : 0;
    state.counters["mlockall"] = rt.locked ? 1 : 0;
    std::filesystem::remove(stem + ".csv");
    std::filesystem::remove(stem + ".wrench.csv");
  }
}
BENCHMARK(BM_NodeLoop1kHzPanda)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// The machine's own floor: the same clock, thread set-up and spin, with no work in the cycle.
// The node's figures above are only as good as these.
void BM_BareClock1kHz(benchmark::State& state) {
  for (auto _ : state) {
    CycleStats stats(1'000'000);
    RealtimeStatus rt;
    std::thread loop([&] {
      rt = enableRealtime(80, true);
      PeriodicClock clock(1'000'000, 10, static_cast<std::int64_t>(spin() * 1e9));
      clock.start();
      const auto cycles = static_cast<std::int64_t>(seconds() * 1000.0);
      for (std::int64_t k = 0; k < cycles; ++k) {
        const std::int64_t deadline = clock.waitNext();
        const std::int64_t wake = monotonicNow_ns();
        stats.add(deadline, wake, monotonicNow_ns());
      }
    });
    loop.join();
    state.SetIterationTime(static_cast<double>(stats.getNumCycles()) * 1e-3);
    report(state, "jitter", stats.getPeriodJitter());
    report(state, "wake", stats.getWakeLatency());
    state.counters["deadline_misses"] = static_cast<double>(stats.getNumDeadlineMisses());
    state.counters["sched_fifo"] = rt.fifo ? 1 : 0;
  }
}
BENCHMARK(BM_BareClock1kHz)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
