#pragma once

#include <array>
#include <cstdint>

namespace odori {

/// Counts of durations in cumulative buckets (Prometheus-style: a duration counts in every
/// bucket whose bound it does not exceed), with their number and sum. Not synchronised.
class LatencyHistogram {
 public:
  static constexpr std::array<double, 12> kBounds = {0.0001, 0.00025, 0.0005, 0.001, 0.0025, 0.005,
                                                     0.01,   0.025,   0.05,   0.1,   0.5,    1.0};
  void Observe(double seconds) {
    for (std::size_t i = 0; i < kBounds.size(); ++i)
      if (seconds <= kBounds[i]) ++counts_[i];
    ++count_;
    sum_ += seconds;
  }
  /// How many took at most kBounds[i].
  [[nodiscard]] const std::array<std::uint64_t, kBounds.size()>& counts() const { return counts_; }
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] double sum() const { return sum_; }

 private:
  std::array<std::uint64_t, kBounds.size()> counts_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
};

}  // namespace odori
