#include "latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace haptictwin::peer {

LatencyStats::LatencyStats(std::size_t expected) : bins_(kBins, 0) {
  samples_.reserve(expected);
}

void LatencyStats::add(std::int64_t latency_ns) {
  if (latency_ns < 0) {
    ++negative_;
    return;
  }
  samples_.push_back(latency_ns);
  ++bins_[static_cast<std::size_t>(std::min<std::int64_t>(latency_ns / kBin_ns, kBins - 1))];
}

nlohmann::json LatencyStats::toJson() const {
  nlohmann::json j = {
      {"count", samples_.size()}, {"negative", negative_}, {"bin_us", kBin_ns / 1000}};
  std::vector<std::int64_t> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  // The nearest-rank percentile: the smallest sample with at least p of them at or below it.
  const auto percentile_us = [&sorted](double p) {
    const double rank = std::ceil(p * static_cast<double>(sorted.size()));
    const std::size_t i = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
    return static_cast<double>(sorted[std::min(i, sorted.size() - 1)]) * 1e-3;
  };
  if (!sorted.empty()) {
    j["p50_us"] = percentile_us(0.50);
    j["p99_us"] = percentile_us(0.99);
    j["max_us"] = static_cast<double>(sorted.back()) * 1e-3;
  }
  nlohmann::json hist = nlohmann::json::array();
  for (int b = 0; b < kBins; ++b) {
    if (bins_[static_cast<std::size_t>(b)] > 0) {
      hist.push_back({b * (kBin_ns / 1000), bins_[static_cast<std::size_t>(b)]});
    }
  }
  j["histogram"] = hist;
  return j;
}

}  // namespace haptictwin::peer
