// Hands the newest value from one thread to another without locks, waiting or allocation: the
// writer (a control loop) never blocks, the reader (a 30-60 Hz viewer) gets the latest complete
// value and skips the ones in between. Three slots: one the writer fills, one the reader holds,
// and one in the middle that the two exchange atomically.
#pragma once

#include <atomic>
#include <type_traits>

namespace haptictwin {

template <typename T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "values are copied with plain assignment");

 public:
  /// Writer side: publishes a copy of `value`. Wait-free.
  void write(const T& value) noexcept {
    slots_[back_] = value;
    back_ = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel) & kIndex;
  }

  /// Reader side: copies the newest value into `out` if one arrived since the last read.
  bool read(T& out) noexcept {
    if (!(middle_.load(std::memory_order_acquire) & kFresh)) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr unsigned kIndex = 3u, kFresh = 4u;
  T slots_[3]{};
  unsigned back_ = 0, front_ = 1;
  std::atomic<unsigned> middle_{2};
};

}  // namespace haptictwin
