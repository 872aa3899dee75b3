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
#include "haptictwin/visual/twin_viewer.hpp"
#include "haptictwin/visual/view_state.hpp"
#include "view_options.hpp"

namespace haptictwin::app {

/// Optional parts of a session. The loop itself allocates nothing per step (a template: the
/// callables are inlined, not held in std::function); the felt-mass sampling it runs each step
/// allocates and is counted apart from the step (getStepAllocations).
struct SessionLoopOptions {
  TwinViewer* viewer = nullptr;  ///< shown each step and played at 1x (paced) when set
  std::atomic<std::uint64_t>* steps_done = nullptr;  ///< advanced every 1024 steps and at the end
  /// The process's allocation counter (getAllocationCount, only in apps that link
  /// haptictwin_alloc_counter): the allocations of the felt-mass sampling are then counted
  /// apart, so that getStepAllocations() is the count of the step alone.
  std::uint64_t (*count_allocations)() noexcept = nullptr;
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
    const std::uint64_t allocations_before = countAllocations();
    std::uint64_t sampling_allocations = 0;
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < steps; ++k) {
      const double t_start_s = step(k);
      failures_.afterStep(t_start_s);
      summary_.add(twin_);
      // Sampling the felt mass allocates; it is not part of the step the per-step count is about.
      const std::uint64_t before_sample = countAllocations();
      summary_.sampleFeltMass(twin_);
      sampling_allocations += countAllocations() - before_sample;
      record(k);
      if (options_.viewer) {
        fillViewState(twin_, "simulation", frame);
        options_.viewer->publish(frame);
        paceTo(start, static_cast<double>(k + 1) * dt_s);
      }
      if (options_.steps_done && (k % 1024) == 1023) options_.steps_done->fetch_add(1024);
    }
    wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    step_allocations_ = countAllocations() - allocations_before - sampling_allocations;
    if (options_.steps_done) options_.steps_done->fetch_add(steps % 1024);
    summary_.setWallTime(wall_s_);
  }

  /// Wall time of the last run() (s).
  double getWallTime_s() const { return wall_s_; }
  /// Allocations in the last run() besides the felt-mass sampling (0 without count_allocations).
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
