#pragma once
// Loop timing statistics over a whole run without allocating in the tick: a histogram of 1 us bins
// up to 100 ms (bigger values fall in the last bin; the true maximum is kept apart).
#include <array>
#include <cstdint>

namespace glider::firmware {

class LatencyHistogram {
 public:
  static constexpr int kBins = 100000;  // 1 us each

  void add(double seconds) {
    const double us = seconds * 1e6;
    const int bin = us <= 0.0 ? 0 : us >= kBins - 1 ? kBins - 1 : static_cast<int>(us);
    ++bins_[static_cast<std::size_t>(bin)];
    ++count_;
    if (seconds > max_) max_ = seconds;
  }
  // The q-quantile (0..1) in seconds, to the bin (1 us).
  double quantile(double q) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::int64_t>(q * static_cast<double>(count_ - 1));
    std::int64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[static_cast<std::size_t>(i)];
      if (seen > rank) return i * 1e-6;
    }
    return max_;
  }
  double max() const { return max_; }
  std::int64_t count() const { return count_; }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::int64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace glider::firmware
