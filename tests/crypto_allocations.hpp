// Counts libcrypto's own allocations (CRYPTO_malloc and friends go to malloc, which the
// operator-new counter of util/allocation_counter.hpp never sees). The functions are installed
// during static initialisation, before main(), because libcrypto refuses new ones once it has
// allocated.
#pragma once

#include <openssl/crypto.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>

namespace haptictwin {

inline std::atomic<std::uint64_t> g_crypto_allocations{0};

inline void* countedCryptoMalloc(std::size_t n, const char*, int) {
  g_crypto_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n);
}
inline void* countedCryptoRealloc(void* p, std::size_t n, const char*, int) {
  g_crypto_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::realloc(p, n);
}
inline void countedCryptoFree(void* p, const char*, int) {
  std::free(p);
}

/// True if the counting functions were installed (checked by the tests that rely on them).
inline const bool g_crypto_counting =
    CRYPTO_set_mem_functions(countedCryptoMalloc, countedCryptoRealloc, countedCryptoFree) == 1;

/// libcrypto allocations so far.
inline std::uint64_t getCryptoAllocationCount() {
  return g_crypto_allocations.load(std::memory_order_relaxed);
}

}  // namespace haptictwin
