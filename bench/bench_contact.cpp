// What contact costs per control cycle (docs/performance.md, "Contact"; docs/contact.md, "Cost"):
// the built-in Panda's cycle (eq. 3-4, the Simbody engine's step, eq. 23 at dt = 1 ms) in three
// scenarios, each timed interleaved with the free cycle so that the ratio compares both in the
// same moments of this shared machine:
//   free   no ContactModel: bench_engines' zero-mean wrench about the home pose
//   cell   the 10-obstacle cell of examples/cell.urdf, the same wrench, nothing touching
//          (checked every cycle)
//   table  the same cell, the tool held on the table top by a 20 N push down (3 s to get
//          there; back to that state every 1000 cycles; contact checked every cycle)
// Reported per scenario (us): p50, p99, the interleaved free p50, their ratio, heap allocations
// per cycle (the project's allocation counter), the contacts seen.
//
// With --profile SCENARIO [STEPS] it runs STEPS cycles (default 2000) of one scenario inside
// runContactCycles() and nothing else, for callgrind's repeatable instruction counts:
//   valgrind --tool=callgrind --toggle-collect='*runContactCycles*' bench_contact --profile table
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_scenarios.hpp"
#include "haptictwin/adapter.hpp"
#include "haptictwin/contact/scene.hpp"
#include "haptictwin/contact/twin_collision.hpp"
#include "haptictwin/engine/engine_options.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"

namespace {

using namespace haptictwin;
using Clock = std::chrono::steady_clock;

enum class Scenario { kFree, kCell, kTable };
const char* toString(Scenario s) {
  return s == Scenario::kFree ? "free" : s == Scenario::kCell ? "cell" : "table";
}

constexpr double kTablePush_N = 20.0;  // down, at F in H (= E in R)
constexpr int kTableSettleSteps = 3000;

struct Setup {
  std::shared_ptr<const RobotModel> model;
  Eigen::VectorXd home;
  std::shared_ptr<const ContactModel> cell;
};

const Setup& getSetup() {
  static const Setup setup = [] {
    Setup s;
    const BuiltinModel panda = getBuiltinModel("panda");
    s.model = std::make_shared<const RobotModel>(loadBuiltinModel("panda"));
    s.home = getHomeConfiguration(panda, *s.model);
    auto cell = std::make_shared<ContactModel>();
    const double resolution_m = cell->params.mesh_resolution_m * s.model->getScale();
    cell->twin_shapes =
        loadTwinCollision(*s.model, panda.urdf, "builtin:panda", {}, resolution_m, {});
    // As apps/panda/panda_table.ini: 30 s/m, so that the tool rests on the table (at the default
    // 1 s/m it bounces); every link of the Panda collides, the costliest case.
    cell->params.dissipation_spm = 30.0;
    VisualOptions cell_meshes;
    cell_meshes.urdf_dir = std::string(HAPTICTWIN_SOURCE_DIR) + "/examples";
    cell->scene = loadScene(cell_meshes.urdf_dir + "/cell.urdf", resolution_m, cell_meshes);
    s.cell = cell;
    return s;
  }();
  return setup;
}

std::unique_ptr<Engine> makePanda(bool with_cell) {
  const Setup& s = getSetup();
  EngineOptions options(EngineKind::kSimbody);
  if (with_cell) options.contact = s.cell;
  auto e = makeEngine(s.model, TwinParameters{}, options);
  e->setState(0.0, s.home, Eigen::VectorXd::Zero(s.model->getNumJoints()));
  return e;
}

Vector6d tablePush() {
  Vector6d w = Vector6d::Zero();
  w[2] = -kTablePush_N;
  return w;
}

Vector6d wrenchAt(Scenario s, std::size_t k) {
  return s == Scenario::kTable
             ? tablePush()
             : bench::freeWrench_F_H(static_cast<int>(k % bench::kFreePeriodSteps));
}

// The engine of a scenario at its start state (the table: after the settling push).
std::unique_ptr<Engine> makeScenario(Scenario s) {
  auto e = makePanda(s != Scenario::kFree);
  if (s == Scenario::kTable)
    for (int k = 0; k < kTableSettleSteps; ++k) bench::benchCycle(*e, tablePush());
  return e;
}

struct Result {
  double p50 = 0, p99 = 0, free_p50 = 0, ratio = 0, allocs = 0;
  int min_contacts = 0, max_contacts = 0;
};
std::map<std::string, Result>& results() {
  static std::map<std::string, Result> r;
  return r;
}

double percentile(std::vector<float>& v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

void BM_Contact(benchmark::State& state, Scenario scenario) {
  std::unique_ptr<Engine> e = makeScenario(scenario);
  std::unique_ptr<Engine> yardstick = makeScenario(Scenario::kFree);
  const double t0 = e->getTime();
  const Eigen::VectorXd q0 = e->getQ(), qd0 = e->getQd();
  std::vector<float> t_e, t_free;
  t_e.reserve(static_cast<std::size_t>(state.max_iterations));
  t_free.reserve(static_cast<std::size_t>(state.max_iterations));
  std::uint64_t allocations = 0;
  int min_contacts = 1 << 30, max_contacts = 0;
  std::size_t k = 0;
  for (auto _ : state) {
    const Vector6d w = wrenchAt(scenario, k);
    if (scenario == Scenario::kTable && k % 1000 == 999) e->setState(t0, q0, qd0);
    ++k;
    const std::uint64_t a0 = getAllocationCount();
    const Clock::time_point c0 = Clock::now();
    benchmark::DoNotOptimize(bench::benchCycle(*e, w));
    const Clock::time_point c1 = Clock::now();
    allocations += getAllocationCount() - a0;
    const double dt = std::chrono::duration<double>(c1 - c0).count();
    state.SetIterationTime(dt);
    t_e.push_back(static_cast<float>(dt * 1e6));
    const int n = e->getContactReport().count;
    min_contacts = std::min(min_contacts, n);
    max_contacts = std::max(max_contacts, n);
    const Vector6d w_free = wrenchAt(Scenario::kFree, k);
    const Clock::time_point c2 = Clock::now();
    benchmark::DoNotOptimize(bench::benchCycle(*yardstick, w_free));
    t_free.push_back(
        static_cast<float>(std::chrono::duration<double>(Clock::now() - c2).count() * 1e6));
  }
  Result r;
  r.p50 = percentile(t_e, 0.5);
  r.p99 = percentile(t_e, 0.99);
  r.free_p50 = percentile(t_free, 0.5);
  r.ratio = r.free_p50 > 0 ? r.p50 / r.free_p50 : 0.0;
  r.allocs = k ? static_cast<double>(allocations) / static_cast<double>(k) : 0.0;
  r.min_contacts = min_contacts;
  r.max_contacts = max_contacts;
  state.counters["p50_us"] = r.p50;
  state.counters["p99_us"] = r.p99;
  state.counters["free_p50_us"] = r.free_p50;
  state.counters["x_free"] = r.ratio;
  state.counters["allocs"] = r.allocs;
  state.counters["contacts_min"] = min_contacts;
  state.counters["contacts_max"] = max_contacts;
  if (scenario != Scenario::kTable && max_contacts != 0)
    state.SkipWithError("the free or cell scenario touched something");
  if (scenario == Scenario::kTable && min_contacts == 0)
    state.SkipWithError("the table scenario lost contact");
  results()[toString(scenario)] = r;
}

// The measured cycles of --profile (the callgrind toggle); noinline keeps the symbol.
__attribute__((noinline)) void runContactCycles(Engine& e, Scenario s, int steps,
                                                Eigen::Isometry3d& X_HF) {
  for (int k = 0; k < steps; ++k)
    X_HF = bench::benchCycle(e, wrenchAt(s, static_cast<std::size_t>(k)));
}

int profile(const std::string& name, int steps) {
  Scenario s = Scenario::kFree;
  if (name == "cell")
    s = Scenario::kCell;
  else if (name == "table")
    s = Scenario::kTable;
  else if (name != "free") {
    std::fprintf(stderr, "bench_contact: --profile free|cell|table [STEPS], not '%s'\n",
                 name.c_str());
    return 2;
  }
  std::unique_ptr<Engine> e = makeScenario(s);
  Eigen::Isometry3d X_HF = Eigen::Isometry3d::Identity();
  const std::uint64_t a0 = getAllocationCount();
  runContactCycles(*e, s, steps, X_HF);
  const std::uint64_t allocations = getAllocationCount() - a0;
  const ContactReport& c = e->getContactReport();
  std::printf(
      "%s: %d cycles, %.3f allocations per cycle, %d contacts at the end (%.3g N), x %.6f\n",
      name.c_str(), steps, static_cast<double>(allocations) / steps, c.count, c.normal_force_N,
      X_HF.translation().x());
  if ((s == Scenario::kTable) != (c.count > 0)) {
    std::fprintf(stderr, "bench_contact: the %s scenario %s\n", name.c_str(),
                 c.count > 0 ? "touched something" : "lost contact");
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "--profile")
    return profile(argv[2], argc > 3 ? std::atoi(argv[3]) : 2000);
  for (Scenario s : {Scenario::kFree, Scenario::kCell, Scenario::kTable}) {
    benchmark::RegisterBenchmark((std::string("BM_Contact/panda/") + toString(s)).c_str(),
                                 BM_Contact, s)
        ->UseManualTime()
        ->MinTime(1.0)
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf(
      "\n| scenario | p50 (us) | p99 (us) | free p50 (us) | x free | allocs/cycle | contacts |\n"
      "| --- | ---: | ---: | ---: | ---: | ---: | --- |\n");
  for (const auto& [name, r] : results()) {
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.2f | %d to %d |\n", name.c_str(), r.p50,
                r.p99, r.free_p50, r.ratio, r.allocs, r.min_contacts, r.max_contacts);
  }
  return 0;
}
