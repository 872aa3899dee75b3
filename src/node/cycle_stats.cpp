#include "haptictwin/node/cycle_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace haptictwin {

DurationHistogram::DurationHistogram(std::int64_t bin_ns, std::int64_t range_ns)
    : bin_ns_(bin_ns), range_ns_(range_ns) {
  if (bin_ns <= 0 || range_ns < bin_ns) {
    throw std::invalid_argument("DurationHistogram: need 0 < bin_ns <= range_ns, got " +
                                std::to_string(bin_ns) + ", " + std::to_string(range_ns));
  }
  bins_.assign(static_cast<std::size_t>((range_ns + bin_ns - 1) / bin_ns), 0);
}

void DurationHistogram::add(std::int64_t ns) noexcept {
  ns = std::max<std::int64_t>(ns, 0);
  if (ns >= range_ns_) {
    ++overflow_;
  } else {
    ++bins_[static_cast<std::size_t>(ns / bin_ns_)];
  }
  if (count_ == 0 || ns > max_ns_) max_ns_ = ns;
  if (count_ == 0 || ns < min_ns_) min_ns_ = ns;
  ++count_;
  sum_ns_ += static_cast<double>(ns);
}

std::int64_t DurationHistogram::calcPercentile_ns(double p) const {
  if (count_ == 0) return 0;
  const auto needed = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(needed, 1)) {
      return std::min(static_cast<std::int64_t>(i + 1) * bin_ns_, max_ns_);
    }
  }
  return max_ns_;
}

void DurationHistogram::reset() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  overflow_ = count_ = 0;
  max_ns_ = min_ns_ = 0;
  sum_ns_ = 0.0;
}

CycleStats::CycleStats(std::int64_t period_ns) : period_ns_(period_ns) {
  if (period_ns <= 0) {
    throw std::invalid_argument("CycleStats: period must be positive, got " +
                                std::to_string(period_ns) + " ns");
  }
}

void CycleStats::add(std::int64_t deadline_ns, std::int64_t wake_ns, std::int64_t end_ns) noexcept {
  wake_latency_.add(wake_ns - deadline_ns);
  work_.add(end_ns - wake_ns);
  if (last_wake_ns_ >= 0) jitter_.add(std::llabs(wake_ns - last_wake_ns_ - period_ns_));
  last_wake_ns_ = wake_ns;
  if (end_ns > deadline_ns + period_ns_) ++misses_;
}

namespace {

void printHistogram(std::ostream& out, const char* name, const DurationHistogram& h) {
  out << name << " p50 " << h.calcPercentile_ns(0.5) * 1e-3 << " us, p99 "
      << h.calcPercentile_ns(0.99) * 1e-3 << " us, p99.9 " << h.calcPercentile_ns(0.999) * 1e-3
      << " us, max " << h.getMax_ns() * 1e-3 << " us";
}

Json histogramJson(const DurationHistogram& h) {
  return {{"p50_us", h.calcPercentile_ns(0.5) * 1e-3},
          {"p99_us", h.calcPercentile_ns(0.99) * 1e-3},
          {"p999_us", h.calcPercentile_ns(0.999) * 1e-3},
          {"max_us", h.getMax_ns() * 1e-3},
          {"mean_us", h.calcMean_ns() * 1e-3}};
}

}  // namespace

void CycleStats::printText(std::ostream& out) const {
  out << getNumCycles() << " cycles at " << 1e9 / static_cast<double>(period_ns_) << " Hz\n  ";
  printHistogram(out, "wake latency", wake_latency_);
  out << "\n  ";
  printHistogram(out, "work per cycle", work_);
  out << "\n  ";
  printHistogram(out, "period jitter", jitter_);
  out << "\n  deadline misses " << misses_ << ", skipped cycles " << skipped_ << "\n";
}

Json CycleStats::toJson() const {
  return {{"cycles", getNumCycles()},
          {"rate_hz", 1e9 / static_cast<double>(period_ns_)},
          {"deadline_misses", misses_},
          {"skipped_cycles", skipped_},
          {"wake_latency", histogramJson(wake_latency_)},
          {"work", histogramJson(work_)},
          {"period_jitter", histogramJson(jitter_)}};
}

}  // namespace haptictwin
