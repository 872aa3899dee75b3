// Sensor sample published -> target received, per target: now - the target's header.stamp, which
// the ROS 2 device sets to the stamp of the newest wrench sample its loop used (CLOCK_REALTIME at
// both ends, one machine). Kept whole (reserved at start) for exact percentiles, and binned.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace haptictwin::peer {

class LatencyStats {
 public:
  static constexpr std::int64_t kBin_ns = 50'000;  ///< histogram bin width (50 us)
  static constexpr int kBins = 400;                ///< up to 20 ms; the last bin holds the rest

  explicit LatencyStats(std::size_t expected);
  /// One target's latency (ns); a negative one (clocks stepped) is counted apart.
  void add(std::int64_t latency_ns);
  std::size_t getCount() const { return samples_.size(); }
  /// {"count", "negative", "p50_us", "p99_us", "max_us", "bin_us", "histogram": [[lo_us, n]...]}
  /// (bins with n > 0 only).
  nlohmann::json toJson() const;

 private:
  std::vector<std::int64_t> samples_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t negative_ = 0;
};

}  // namespace haptictwin::peer
