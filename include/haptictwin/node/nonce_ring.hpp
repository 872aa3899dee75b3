// The last N nonces, in a fixed array (no allocation): the node's recent Hellos (a Welcome must
// echo one) and the device's seen Hellos (a repeat is a replay).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "haptictwin/node/protocol.hpp"

namespace haptictwin {

template <std::size_t N>
class NonceRing {
  static_assert(N > 0, "a ring holds at least one nonce");

 public:
  /// True if nonce is among the last N pushed since clear(). At most N compares.
  bool contains(const Nonce& nonce) const noexcept {
    const std::uint64_t n = pushed_ < N ? pushed_ : N;
    for (std::uint64_t k = 0; k < n; ++k) {
      if (nonces_[k] == nonce) return true;
    }
    return false;
  }
  /// Remembers nonce, forgetting the oldest once N are held.
  void push(const Nonce& nonce) noexcept {
    nonces_[pushed_ % N] = nonce;
    ++pushed_;
  }
  void clear() noexcept { pushed_ = 0; }
  bool empty() const noexcept { return pushed_ == 0; }

 private:
  std::array<Nonce, N> nonces_{};
  std::uint64_t pushed_ = 0;  // the next goes to pushed_ % N
};

}  // namespace haptictwin
