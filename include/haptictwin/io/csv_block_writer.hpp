// Rows of numbers written as CSV through one block: each cell formatted by csvNumber() into the
// block, one stream call per block. The stream's per-call cost (a sentry per cell and
// separator) was a third of the formatting (docs/performance.md, "Batch").
#pragma once

#include <cstddef>
#include <memory>
#include <ostream>

#include "haptictwin/io/number_text.hpp"

namespace haptictwin {

class CsvBlockWriter {
 public:
  /// Bytes formatted before they go to the stream.
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 16;

  /// Allocates the block once: a writer kept by its owner (a streamed recording) serves every
  /// chunk without a further allocation.
  explicit CsvBlockWriter(std::ostream& out)
      : out_(out), block_(new char[kBlockBytes]), p_(block_.get()) {}
  CsvBlockWriter(const CsvBlockWriter&) = delete;
  CsvBlockWriter& operator=(const CsvBlockWriter&) = delete;

  /// Appends `v` in its shortest round-trip form (replays are bit-exact), then ',' or, for the
  /// last cell of a row, '\n'.
  void cell(double v, bool last_in_row) {
    if (static_cast<std::size_t>(block_.get() + kBlockBytes - p_) < kMaxCellBytes) flush();
    p_ = csvNumber(p_, block_.get() + kBlockBytes, v);
    *p_++ = last_in_row ? '\n' : ',';
  }

  /// Hands the block's bytes to the stream. Call it when the rows are written: the destructor
  /// does not (a stream error must reach the caller, not a destructor).
  void flush() {
    out_.write(block_.get(), p_ - block_.get());
    p_ = block_.get();
  }

 private:
  static constexpr std::size_t kMaxCellBytes = kMaxCsvNumberChars + 1;  // the number, ',' or '\n'
  std::ostream& out_;
  std::unique_ptr<char[]> block_;
  char* p_;
};

}  // namespace haptictwin
