// Internal: an idlc sequence (_maximum, _length, _buffer, _release) that points into storage the
// caller owns, for writing a sample without copying it into Cyclone-allocated memory.
#pragma once

#include <cstdint>
#include <vector>

namespace haptictwin::detail {

/// `seq` views `storage` (never freed by Cyclone: _release false). `storage` must outlive every
/// dds_write of the sample and hold at most UINT32_MAX elements (the caller bounds it).
template <typename Sequence, typename T>
void pointSequence(Sequence& seq, std::vector<T>& storage) {
  seq._maximum = seq._length = static_cast<std::uint32_t>(storage.size());
  seq._buffer = storage.data();
  seq._release = false;
}

}  // namespace haptictwin::detail
