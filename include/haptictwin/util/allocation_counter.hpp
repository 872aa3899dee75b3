// Counts heap allocations made through the global operator new in the process that links
// haptictwin_alloc_counter (apps and tests only: the library itself never replaces operator
// new). Used to check that the per-cycle path does not allocate more over time.
#pragma once

#include <cstdint>

namespace haptictwin {

/// Number of calls to any global operator new (and malloc-backed array forms) so far.
std::uint64_t getAllocationCount() noexcept;

/// The same, made by the calling thread only: what a loop counts around its own steps while
/// other threads (a view, a writer, other batch jobs) allocate as they like.
std::uint64_t getThreadAllocationCount() noexcept;

}  // namespace haptictwin
