// The one session loop of the apps (haptictwin-run, the closed-loop apps, both batch inputs):
// step, note a failed step, summarise, sample the felt mass, record, show and pace, report
// progress. What differs between them is passed in: how a step is taken (a wrench source or the
// closed loop) and what is recorded.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "failed_steps.hpp"
#include "haptictwin/io/session_summary.hpp"
#include "haptictwin/twin.hpp"
#include "haptictwin/util/allocation_counter.hpp"
#include "haptictwin/visual/twin_viewer.hpp"
#include "haptictwin/visual/view_state.hpp"
#include "view_options.hpp"

namespace haptictwin::app {

/// Optional parts of a session. The loop itself allocates nothing per step (a template: the
/// callables are inlined, not held in std::function); its per-step allocation count is taken
/// around each step alone (getStepAllocations), not around the felt-mass sampling, the
/// recording or the view, which allocate or run on other threads.
struct SessionLoopOptions {
  TwinViewer* viewer = nullptr;  ///< shown each step and played at 1x (paced) when set
  std::atomic<std::uint64_t>* steps_done = nullptr;  ///< advanced every 1024 steps and at the end
  /// The allocation counter read around each step: by default the calling thread's (the one
  /// that steps the twin), so other threads' allocations (a view, other batch jobs) are not
  /// counted. Tests pass their own.
  std::uint64_t (*count_allocations)() noexcept = &getThreadAllocationCount;
};

class SessionLoop {
 public:
  SessionLoop(const Twin& twin, SessionSummary& summary, FailedStepWatch& failures,
              SessionLoopOptions options = {})
      : twin_(twin), summary_(summary), failures_(failures), options_(options) {}

  /// Runs `steps` steps of dt_s. `step(k)` takes step k and returns the time (s) at which it
  /// started; `record(k)` records its result. Sets the summary's wall time (s).
  template <class Step, class Record>
  void run(std::size_t steps, double dt_s, Step&& step, Record&& record) {
    ViewState frame;
    step_allocations_ = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < steps; ++k) {
      const std::uint64_t before_step = countAllocations();
      const double t_start_s = step(k);
      step_allocations_ += countAllocations() - before_step;
      failures_.afterStep(t_start_s);
      summary_.add(twin_);
      summary_.sampleFeltMass(twin_);  // allocates, outside the count: not part of the step
      record(k);
      if (options_.viewer) {
        fillViewState(twin_, "simulation", frame);
        options_.viewer->publish(frame);
        paceTo(start, static_cast<double>(k + 1) * dt_s);
      }
      if (options_.steps_done && (k % 1024) == 1023) options_.steps_done->fetch_add(1024);
    }
    wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options_.steps_done) options_.steps_done->fetch_add(steps % 1024);
    summary_.setWallTime(wall_s_);
    if (options_.count_allocations) summary_.setAllocations(step_allocations_);
  }

  /// Wall time of the last run() (s).
  double getWallTime_s() const { return wall_s_; }
  /// Allocations counted around the steps of the last run() (also given to the summary).
  std::uint64_t getStepAllocations() const { return step_allocations_; }

 private:
  std::uint64_t countAllocations() const {
    return options_.count_allocations ? options_.count_allocations() : 0;
  }

  const Twin& twin_;
  SessionSummary& summary_;
  FailedStepWatch& failures_;
  SessionLoopOptions options_;
  double wall_s_ = 0.0;
  std::uint64_t step_allocations_ = 0;
};

}  // namespace haptictwin::app
