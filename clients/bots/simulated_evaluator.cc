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

Taste::Taste(std::uint64_t seed, std::shared_ptr<const ElementCoordinates> coordinates,
             double width)
    : seed_(seed), coordinates_(std::move(coordinates)), width_(width) {
  if (!coordinates_) return;
  for (const std::vector<std::int64_t>& ids : coordinates_->limbs) {
    // The RMS distance of the limb's elements from their mean, per joint.
    std::vector<double> mean;
    std::size_t n = 0;
    for (std::int64_t id : ids)
      if (auto it = coordinates_->at.find(id); it != coordinates_->at.end()) {
        if (mean.empty()) mean.assign(it->second.size(), 0.0);
        if (it->second.size() != mean.size()) continue;
        for (std::size_t j = 0; j < mean.size(); ++j) mean[j] += it->second[j];
        ++n;
      }
    double variance = 0.0;
    if (n > 0 && !mean.empty()) {
      for (double& m : mean) m /= static_cast<double>(n);
      for (std::int64_t id : ids)
        if (auto it = coordinates_->at.find(id);
            it != coordinates_->at.end() && it->second.size() == mean.size())
          for (std::size_t j = 0; j < mean.size(); ++j)
            variance += (it->second[j] - mean[j]) * (it->second[j] - mean[j]);
      variance /= static_cast<double>(n * mean.size());
    }
    widths_.push_back(width * std::max(std::sqrt(variance), 1e-6));
  }
}

const std::vector<double>* Taste::Ideal(std::size_t criterion, std::size_t limb) const {
  if (!coordinates_ || limb >= coordinates_->limbs.size() || coordinates_->limbs[limb].empty())
    return nullptr;
  const std::vector<std::int64_t>& ids = coordinates_->limbs[limb];
  const std::uint64_t h = SplitMix(seed_ ^ SplitMix(0x6964656131ull + criterion * 131 + limb));
  auto it = coordinates_->at.find(ids[h % ids.size()]);
  return it == coordinates_->at.end() ? nullptr : &it->second;
}

double Taste::Liking(std::size_t criterion, std::size_t limb, std::int64_t element) const {
  if (const std::vector<double>* ideal = Ideal(criterion, limb)) {
    auto it = coordinates_->at.find(element);
    if (it != coordinates_->at.end() && it->second.size() == ideal->size() && !ideal->empty()) {
      double d2 = 0.0;
      for (std::size_t j = 0; j < ideal->size(); ++j)
        d2 += (it->second[j] - (*ideal)[j]) * (it->second[j] - (*ideal)[j]);
      d2 /= static_cast<double>(ideal->size());
      const double w = widths_[limb];
      return std::min(std::exp(-d2 / (2.0 * w * w)), 1.0 - 1e-12);
    }
  }
  const std::uint64_t key = SplitMix(seed_ ^ SplitMix(criterion * 0x100000001b3ull + limb));
  return Uniform(SplitMix(key ^ static_cast<std::uint64_t>(element)));
}

double Taste::True(std::size_t criterion, const std::vector<std::int64_t>& elements) const {
  if (elements.empty()) return 0.5;
  double sum = 0.0;
  for (std::size_t limb = 0; limb < elements.size(); ++limb)
    sum += Liking(criterion, limb, elements[limb]);
  return sum / static_cast<double>(elements.size());
}

SimulatedEvaluator::SimulatedEvaluator(const Taste& panel, EvaluatorProfile profile,
                                       std::uint64_t seed)
    : panel_(panel),
      own_(SplitMix(seed ^ 0x6f776e7461737465ull), panel.coordinates(), panel.width()),
      profile_(profile),
      random_(seed) {}

double SimulatedEvaluator::Normal() {
  // Box-Muller on the engine's bits: the same numbers on every standard library.
  const double u1 = (static_cast<double>(random_() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(random_() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

int SimulatedEvaluator::Score(std::size_t criterion, int min, int max,
                              const std::vector<std::int64_t>& elements) {
  return ScoreRoutine(criterion, min, max, std::vector<std::vector<std::int64_t>>{elements});
}

int SimulatedEvaluator::ScoreRoutine(std::size_t criterion, int min, int max,
                                     const std::vector<std::vector<std::int64_t>>& postures) {
  double taste = 0.0;
  for (const std::vector<std::int64_t>& elements : postures)
    taste += (profile_.agreement * panel_.True(criterion, elements) +
              (1.0 - profile_.agreement) * own_.True(criterion, elements)) /
             static_cast<double>(std::max<std::size_t>(postures.size(), 1));
  const double noise = profile_.noise * (1.0 + profile_.fatigue * rated_) * Normal();
  ++rated_;
  const double x = std::clamp(taste + profile_.bias + noise, 0.0, 1.0);
  return min + static_cast<int>(std::lround(x * (max - min)));
}

Taste PanelTaste(std::uint64_t seed, std::shared_ptr<const ElementCoordinates> coordinates,
                 double width) {
  return Taste(SplitMix(seed), std::move(coordinates), width);
}

std::vector<SimulatedEvaluator> SimulatedPanel(
    int count, std::uint64_t seed, EvaluatorProfile base, double bias_spread,
    std::shared_ptr<const ElementCoordinates> coordinates, double width) {
  const Taste taste = PanelTaste(seed, std::move(coordinates), width);
  std::vector<SimulatedEvaluator> panel;
  for (int i = 0; i < count; ++i) {
    EvaluatorProfile p = base;
    p.bias = count > 1 ? bias_spread * (2.0 * i / (count - 1) - 1.0) : 0.0;
    panel.emplace_back(taste, p, SplitMix(seed + 1 + static_cast<std::uint64_t>(i)));
  }
  return panel;
}

}  // namespace odori::bots
