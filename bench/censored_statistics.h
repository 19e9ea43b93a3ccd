#pragma once

// Statistics for counts that may be censored (a session that never reached its target counts
// only as "more than its budget"): paired ratios with a bootstrap interval, and Kaplan-Meier
// medians. Header-only, for the benchmarks.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace odori::bench {

/// A count until an event, or, when `reached` is false, the count at which watching stopped.
struct Censored {
  double value = 0.0;
  bool reached = false;
};

/// The Kaplan-Meier estimate of the median count until the event: the smallest count at which
/// the estimated share of seeds still waiting falls to one half or below. nullopt when it never
/// does (more than half never reached the event within what was watched).
inline std::optional<double> KaplanMeierMedian(std::vector<Censored> samples) {
  std::sort(samples.begin(), samples.end(), [](const Censored& a, const Censored& b) {
    // At equal counts events come before censorings, as the estimator has it.
    return a.value != b.value ? a.value < b.value : a.reached > b.reached;
  });
  double waiting = 1.0;
  std::size_t at_risk = samples.size();
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i, events = 0;
    while (j < samples.size() && samples[j].value == samples[i].value) {
      events += samples[j].reached ? 1 : 0;
      ++j;
    }
    if (events > 0) {
      waiting *= 1.0 - static_cast<double>(events) / static_cast<double>(at_risk);
      if (waiting <= 0.5 + 1e-12) return samples[i].value;
    }
    at_risk -= j - i;
    i = j;
  }
  return std::nullopt;
}

/// The geometric mean of paired ratios, with a percentile bootstrap interval over the pairs
/// (`resamples` draws from a fixed seed, so that the figure repeats).
struct RatioInterval {
  double geometric_mean = 0.0;
  double low = 0.0, high = 0.0;  ///< the 2.5th and 97.5th percentiles
};

inline RatioInterval GeometricMeanRatio(const std::vector<double>& ratios, int resamples = 4000,
                                        std::uint64_t seed = 20261224) {
  RatioInterval out;
  if (ratios.empty()) return out;
  std::vector<double> logs;
  for (double r : ratios) logs.push_back(std::log(r));
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  out.geometric_mean = std::exp(mean(logs));
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<std::size_t> pick(0, logs.size() - 1);
  std::vector<double> means, draw(logs.size());
  for (int b = 0; b < resamples; ++b) {
    for (double& x : draw) x = logs[pick(random)];
    means.push_back(mean(draw));
  }
  std::sort(means.begin(), means.end());
  auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(means.size() - 1) + 0.5);
    return std::exp(means[k]);
  };
  out.low = at(0.025);
  out.high = at(0.975);
  return out;
}

}  // namespace odori::bench
