// A bounded single-producer single-consumer queue of trivially copyable records. The real-time
// loop pushes without locking, allocating or waiting; a writer thread pops. Storage is reserved
// once at construction.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace haptictwin {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "records are copied with plain assignment");

 public:
  /// Room for `capacity` records (rounded up to a power of two; throws std::invalid_argument
  /// for 0 or absurd sizes).
  explicit SpscRing(std::size_t capacity) {
    if (capacity == 0 || capacity > (std::size_t{1} << 40)) {
      throw std::invalid_argument("SpscRing: capacity must be in [1, 2^40], got " +
                                  std::to_string(capacity));
    }
    std::size_t size = 1;
    while (size < capacity) size <<= 1;
    mask_ = size - 1;
    slots_ = std::make_unique<T[]>(size);
  }

  std::size_t getCapacity() const { return mask_ + 1; }

  /// Producer side. False (and nothing stored) when the ring is full. Wait-free.
  bool push(const T& record) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ > mask_) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ > mask_) return false;
    }
    slots_[head & mask_] = record;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer side. False when empty.
  bool pop(T& record) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    record = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Records pushed and not yet popped (approximate while both sides run).
  std::size_t size() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                    tail_.load(std::memory_order_acquire));
  }

 private:
  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  // Producer and consumer indices on separate cache lines, each with a cached copy of the other.
  alignas(64) std::atomic<std::uint64_t> head_{0};
  std::uint64_t tail_cache_ = 0;
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  std::uint64_t head_cache_ = 0;
};

}  // namespace haptictwin
