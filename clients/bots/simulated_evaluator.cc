#include "clients/bots/simulated_evaluator.h"

#include <algorithm>
#include <cmath>

namespace odori::bots {
namespace {

std::uint64_t SplitMix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double Uniform(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

}  // namespace

double Taste::True(std::size_t criterion, const std::vector<std::int64_t>& elements) const {
  if (elements.empty()) return 0.5;
  double sum = 0.0;
  for (std::size_t limb = 0; limb < elements.size(); ++limb) {
    std::uint64_t h = SplitMix(seed_ ^ SplitMix(criterion * 0x100000001b3ull + limb));
    h = SplitMix(h ^ static_cast<std::uint64_t>(elements[limb]));
    sum += Uniform(h);
  }
  return sum / static_cast<double>(elements.size());
}

SimulatedEvaluator::SimulatedEvaluator(const Taste& panel, EvaluatorProfile profile,
                                       std::uint64_t seed)
    : panel_(panel), own_(SplitMix(seed ^ 0x6f776e7461737465ull)), profile_(profile), random_(seed) {}

double SimulatedEvaluator::Normal() {
  // Box-Muller on the engine's bits: the same numbers on every standard library.
  const double u1 = (static_cast<double>(random_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(random_() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

int SimulatedEvaluator::Score(std::size_t criterion, int min, int max,
                              const std::vector<std::int64_t>& elements) {
  const double taste = profile_.agreement * panel_.True(criterion, elements) +
                       (1.0 - profile_.agreement) * own_.True(criterion, elements);
  const double noise = profile_.noise * (1.0 + profile_.fatigue * rated_) * Normal();
  ++rated_;
  const double x = std::clamp(taste + profile_.bias + noise, 0.0, 1.0);
  return min + static_cast<int>(std::lround(x * (max - min)));
}

std::vector<SimulatedEvaluator> SimulatedPanel(int count, std::uint64_t seed,
                                               EvaluatorProfile base, double bias_spread) {
  const Taste taste(SplitMix(seed));
  std::vector<SimulatedEvaluator> panel;
  for (int i = 0; i < count; ++i) {
    EvaluatorProfile p = base;
    p.bias = count > 1 ? bias_spread * (2.0 * i / (count - 1) - 1.0) : 0.0;
    panel.emplace_back(taste, p, SplitMix(seed + 1 + static_cast<std::uint64_t>(i)));
  }
  return panel;
}

}  // namespace odori::bots
