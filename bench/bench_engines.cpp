// One control cycle (measured wrench at F in H in, flange setpoint X_HF* out: eq. 3-4, the
// engine's step, eq. 23) of each engine on each built-in model at dt = 1 ms, in free motion and
// with joints held at their limits (Google Benchmark; docs/performance.md).
//
// Engines: "simbody" (the product: our StopStepper driving Simbody), "simbody-stepper"
// (Simbody's own SemiExplicitEulerTimeStepper with PGS, what the product used before),
// "reference" (KDL, RK4, exact LCP) and, where libmujoco-dev is installed, "mujoco" (MuJoCo
// 2.2.2 on the same chain, inertia, damping and wrench: bench/mujoco_twin.hpp).
//
// Every engine's cycle is interleaved with a MuJoCo cycle on the same model and scenario and
// both are timed, so the ratio engine/MuJoCo compares the two in the same moments of this
// shared machine. Reported per benchmark (us): the engine's cycle p50, p99, p99.9 and max, the
// interleaved MuJoCo p50, their ratio, heap allocations per cycle, and the fewest stops held at
// the checks (every 1000 cycles).
// HAPTICTWIN_BENCH_DIST=DIR also writes each engine's cycle-time distribution as
// DIR/<engine>_<model>_<scenario>.csv (exceedance fraction, cycle time in us) for the plot.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_scenarios.hpp"
#include "haptictwin/adapter.hpp"
#include "haptictwin/engine/engine.hpp"
#include "haptictwin/engine/reference_engine.hpp"
#include "haptictwin/engine/simbody_engine.hpp"
#include "haptictwin/model/builtin_models.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#ifdef HAPTICTWIN_HAVE_MUJOCO
#include "mujoco_twin.hpp"
#endif

namespace {

using namespace haptictwin;
using Clock = std::chrono::steady_clock;

constexpr double kDt = bench::kBenchDt;  // s

enum class Scenario { kFree, kLimits };
const char* toString(Scenario s) {
  return s == Scenario::kFree ? "free" : "limits";
}

// One control cycle of some engine.
class CycleRunner {
 public:
  virtual ~CycleRunner() = default;
  virtual void cycle(const Vector6d& wrench_F_H) = 0;
  virtual int countStopsEngaged() const = 0;
  virtual double getQ0() const = 0;  // keeps the results observable
  /// Saves / restores the joint state (not part of a cycle; may allocate).
  virtual void saveState() = 0;
  virtual void restoreState() = 0;
};

class EngineRunner final : public CycleRunner {
 public:
  explicit EngineRunner(std::unique_ptr<Engine> engine) : engine_(std::move(engine)) {}
  void cycle(const Vector6d& wrench_F_H) override {
    const Vector6d wrench_E_R = calcWrench_E_R(wrench_F_H, X_HR_, engine_->getX_RE(), X_EF_);
    engine_->step(kDt, wrench_E_R);
    X_HF_ = calcX_HF_setpoint(X_HR_, engine_->getX_RE(), X_EF_);
  }
  int countStopsEngaged() const override { return bench::countStopsHeld(*engine_); }
  double getQ0() const override { return engine_->getQ()[0] + X_HF_.translation().x(); }
  void saveState() override {
    q_ = engine_->getQ();
    qd_ = engine_->getQd();
  }
  void restoreState() override { engine_->setState(engine_->getTime(), q_, qd_); }

 private:
  std::unique_ptr<Engine> engine_;
  Eigen::VectorXd q_, qd_;
  Eigen::Isometry3d X_HR_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_EF_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_HF_ = Eigen::Isometry3d::Identity();
};

#ifdef HAPTICTWIN_HAVE_MUJOCO
class MujocoRunner final : public CycleRunner {
 public:
  MujocoRunner(const RobotModel& model, const Eigen::VectorXd& q0)
      : twin_(model, TwinParameters{}, kDt, q0) {}
  void cycle(const Vector6d& wrench_F_H) override {
    const Eigen::Isometry3d X_RE = twin_.calcX_RE();
    twin_.step(calcWrench_E_R(wrench_F_H, X_HR_, X_RE, X_EF_));
    X_HF_ = calcX_HF_setpoint(X_HR_, twin_.calcX_RE(), X_EF_);
  }
  int countStopsEngaged() const override { return twin_.getNumLimitsActive(); }
  double getQ0() const override { return twin_.getQ()[0] + X_HF_.translation().x(); }
  void saveState() override {
    q_ = twin_.getQ();
    qd_ = twin_.getQd();
  }
  void restoreState() override { twin_.setState(q_, qd_); }

 private:
  bench::MujocoTwin twin_;
  Eigen::VectorXd q_, qd_;
  Eigen::Isometry3d X_HR_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_EF_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_HF_ = Eigen::Isometry3d::Identity();
};
#endif

struct ModelCase {
  std::shared_ptr<const RobotModel> model;
  Eigen::VectorXd home;
  Vector6d push;  // holds at least one joint on a limit (chosen below)
};

// The push (bench_scenarios.hpp) that holds a stop from 3 s to 4 s on the Simbody engine.
const ModelCase& getCase(const std::string& name) {
  static std::map<std::string, ModelCase> cases;
  auto it = cases.find(name);
  if (it != cases.end()) return it->second;
  ModelCase c;
  c.model = std::make_shared<const RobotModel>(loadBuiltinModel(name));
  c.home = getHomeConfiguration(getBuiltinModel(name), *c.model);
  c.push = bench::findHoldingPush(c.model, c.home);
  return cases.emplace(name, c).first->second;
}

std::unique_ptr<CycleRunner> makeRunner(const std::string& engine, const ModelCase& c) {
  if (engine == "simbody") {
    auto e = makeSimbodyEngine(c.model, TwinParameters{});
    e->setState(0.0, c.home, Eigen::VectorXd::Zero(c.model->getNumJoints()));
    return std::make_unique<EngineRunner>(std::move(e));
  }
  if (engine == "simbody-stepper") {
    SimbodySolverOptions o;
    o.stepper = SimbodySolverOptions::Stepper::kSemiExplicitEuler;
    auto e = makeSimbodyEngine(c.model, TwinParameters{}, o);
    e->setState(0.0, c.home, Eigen::VectorXd::Zero(c.model->getNumJoints()));
    return std::make_unique<EngineRunner>(std::move(e));
  }
  if (engine == "reference") {
    auto e = makeReferenceEngine(c.model, TwinParameters{});
    e->setState(0.0, c.home, Eigen::VectorXd::Zero(c.model->getNumJoints()));
    return std::make_unique<EngineRunner>(std::move(e));
  }
#ifdef HAPTICTWIN_HAVE_MUJOCO
  if (engine == "mujoco") return std::make_unique<MujocoRunner>(*c.model, c.home);
#endif
  return nullptr;
}

struct Result {
  std::string engine, model, scenario;
  double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;  // us
  double mujoco_p50 = 0, ratio = 0;                      // us, dimensionless
  double allocs_per_cycle = 0;
  int stops = 0, mujoco_stops = 0;
  std::vector<float> samples_us;  // sorted
};
std::map<std::string, Result>& results() {
  static std::map<std::string, Result> r;
  return r;
}

double percentile(const std::vector<float>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const size_t i = std::min(
      sorted.size() - 1,
      static_cast<size_t>(std::ceil(p * static_cast<double>(sorted.size()))) - (p > 0 ? 1 : 0));
  return sorted[i];
}

void BM_Cycle(benchmark::State& state, const std::string& engine, const std::string& model,
              Scenario scenario) {
  const ModelCase& c = getCase(model);
  std::unique_ptr<CycleRunner> runner = makeRunner(engine, c);
  if (!runner) {
    state.SkipWithError("engine not built");
    return;
  }
  std::unique_ptr<CycleRunner> yardstick =
      engine == "mujoco" ? nullptr : makeRunner("mujoco", c);  // null without MuJoCo
  // With limits: 3 s of the push put a stop on; every 1 s of cycles go back to that state, so
  // every cycle measured has the stop held (a constant push need not hold it for minutes).
  if (scenario == Scenario::kLimits) {
    for (int k = 0; k < 3000; ++k) {
      runner->cycle(c.push);
      if (yardstick) yardstick->cycle(c.push);
    }
    runner->saveState();
    if (yardstick) yardstick->saveState();
  }
  int stops_min = 1000;
  std::vector<float> t_engine, t_mujoco;
  t_engine.reserve(static_cast<size_t>(state.max_iterations));
  if (yardstick) t_mujoco.reserve(static_cast<size_t>(state.max_iterations));
  std::uint64_t allocations = 0;
  size_t k = 0;
  for (auto _ : state) {
    // Computed outside the timed region, as the push is.
    const Vector6d w = scenario == Scenario::kFree
                           ? bench::freeWrench_F_H(static_cast<int>(k % bench::kFreePeriodSteps))
                           : c.push;
    if (scenario == Scenario::kLimits && k % 1000 == 999) {
      stops_min = std::min(stops_min, runner->countStopsEngaged());
      runner->restoreState();
      if (yardstick) yardstick->restoreState();
    }
    ++k;
    const std::uint64_t a0 = getAllocationCount();
    const Clock::time_point t0 = Clock::now();
    runner->cycle(w);
    const Clock::time_point t1 = Clock::now();
    allocations += getAllocationCount() - a0;
    const double dt_engine = std::chrono::duration<double>(t1 - t0).count();
    state.SetIterationTime(dt_engine);
    t_engine.push_back(static_cast<float>(dt_engine * 1e6));
    if (yardstick) {
      const Clock::time_point t2 = Clock::now();
      yardstick->cycle(w);
      t_mujoco.push_back(
          static_cast<float>(std::chrono::duration<double>(Clock::now() - t2).count() * 1e6));
    }
  }
  benchmark::DoNotOptimize(runner->getQ0());

  Result r;
  r.engine = engine;
  r.model = model;
  r.scenario = toString(scenario);
  std::sort(t_engine.begin(), t_engine.end());
  std::sort(t_mujoco.begin(), t_mujoco.end());
  r.p50 = percentile(t_engine, 0.5);
  r.p99 = percentile(t_engine, 0.99);
  r.p999 = percentile(t_engine, 0.999);
  r.max = t_engine.empty() ? 0.0 : t_engine.back();
  double sum = 0.0;
  for (float v : t_engine) sum += v;
  r.mean = t_engine.empty() ? 0.0 : sum / static_cast<double>(t_engine.size());
  r.mujoco_p50 = engine == "mujoco" ? r.p50 : percentile(t_mujoco, 0.5);
  r.ratio = r.mujoco_p50 > 0 ? r.p50 / r.mujoco_p50 : 0.0;
  r.allocs_per_cycle = k ? static_cast<double>(allocations) / static_cast<double>(k) : 0.0;
  r.stops = std::min(stops_min, runner->countStopsEngaged());  // the fewest seen
  r.mujoco_stops = yardstick ? yardstick->countStopsEngaged() : r.stops;
  state.counters["p50_us"] = r.p50;
  state.counters["p99_us"] = r.p99;
  state.counters["p999_us"] = r.p999;
  state.counters["max_us"] = r.max;
  if (r.mujoco_p50 > 0) {
    state.counters["mujoco_p50_us"] = r.mujoco_p50;
    state.counters["x_mujoco"] = r.ratio;
  }
  state.counters["allocs"] = r.allocs_per_cycle;
  state.counters["stops"] = r.stops;
  if (scenario == Scenario::kFree && r.stops != 0) {
    state.SkipWithError("free-motion scenario reached a limit");
  }
  if (scenario == Scenario::kLimits && r.stops == 0) {
    state.SkipWithError("limits scenario engages no stop");
  }
  r.samples_us = std::move(t_engine);
  results()[engine + "/" + model + "/" + r.scenario] = std::move(r);
}

// Exceedance curve: for fractions 1 .. 1/N on a log scale, the cycle time exceeded by it.
void writeDistribution(const std::string& dir, const Result& r) {
  const std::string path = dir + "/" + r.engine + "_" + r.model + "_" + r.scenario + ".csv";
  std::ofstream out(path);
  out << "exceedance,cycle_us\n";
  const size_t n = r.samples_us.size();
  for (double f = 1.0; f * static_cast<double>(n) >= 1.0; f /= 1.25) {
    const size_t i = std::min(n - 1, static_cast<size_t>((1.0 - f) * static_cast<double>(n)));
    out << f << ',' << r.samples_us[i] << '\n';
  }
  out << 1.0 / static_cast<double>(n) << ',' << r.samples_us.back() << '\n';
  if (!out) std::fprintf(stderr, "bench_engines: could not write %s\n", path.c_str());
}

void printTable() {
  std::printf(
      "\n| model | scenario | engine | p50 (us) | p99 (us) | p99.9 (us) | max (us) | MuJoCo "
      "p50 (us) | x MuJoCo | allocs/cycle | stops held |\n"
      "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
  for (const auto& [key, r] : results()) {
    std::printf(
        "| %s | %s | %s | %.2f | %.2f | %.2f | %.1f | %.2f | %.2f | %.2f | %d (MuJoCo %d) |\n",
        r.model.c_str(), r.scenario.c_str(), r.engine.c_str(), r.p50, r.p99, r.p999, r.max,
        r.mujoco_p50, r.ratio, r.allocs_per_cycle, r.stops, r.mujoco_stops);
  }
}

void registerAll() {
  std::vector<std::string> engines = {"simbody", "simbody-stepper", "reference"};
#ifdef HAPTICTWIN_HAVE_MUJOCO
  engines.insert(engines.begin(), "mujoco");
#endif
  for (const std::string& model : listBuiltinModels()) {
    for (Scenario s : {Scenario::kFree, Scenario::kLimits}) {
      for (const std::string& e : engines) {
        benchmark::RegisterBenchmark(("BM_Cycle/" + model + "/" + toString(s) + "/" + e).c_str(),
                                     BM_Cycle, e, model, s)
            ->UseManualTime()
            ->MinTime(1.0)
            ->Unit(benchmark::kMicrosecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#ifndef HAPTICTWIN_HAVE_MUJOCO
  std::fprintf(stderr,
               "bench_engines: built without MuJoCo (libmujoco-dev): no yardstick ratios\n");
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable();
  if (const char* dir = std::getenv("HAPTICTWIN_BENCH_DIST")) {
    for (const auto& [key, r] : results()) writeDistribution(dir, r);
  }
  return 0;
}
