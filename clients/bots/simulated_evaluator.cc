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

Taste::Taste(std::uint64_t seed, std::shared_ptr<const ElementCoordinates> coordinates)
    : seed_(seed), coordinates_(std::move(coordinates)) {
  if (!coordinates_) return;
  auto likings = std::make_shared<Likings>(kSmoothCriteria);
  for (std::size_t c = 0; c < kSmoothCriteria; ++c)
    for (std::size_t l = 0; l < coordinates_->limbs.size(); ++l) {
      const std::vector<const std::vector<double>*> targets = LookedFor(c, l);
      std::vector<std::pair<double, std::int64_t>> by_distance;
      for (std::int64_t id : coordinates_->limbs[l])
        if (auto it = coordinates_->at.find(id); it != coordinates_->at.end())
          if (auto d2 = SquaredDistance(targets, it->second)) by_distance.emplace_back(*d2, id);
      std::sort(by_distance.begin(), by_distance.end());
      // An element's share is of the elements at least as far as it: the closest score 1 (all
      // of a limb's learned elements alike, on retention), the farthest 1/n.
      std::unordered_map<std::int64_t, double>& liking = (*likings)[c].emplace_back();
      const double n = static_cast<double>(by_distance.size());
      for (std::size_t first = 0; first < by_distance.size();) {
        std::size_t last = first;
        while (last + 1 < by_distance.size() && by_distance[last + 1].first == by_distance[first].first)
          ++last;
        const double share = (n - static_cast<double>(first)) / n;
        for (std::size_t k = first; k <= last; ++k)
          liking[by_distance[k].second] = std::min(share * share * share, 1.0 - 1e-12);
        first = last + 1;
      }
    }
  likings_ = std::move(likings);
}

std::vector<const std::vector<double>*> Taste::LookedFor(std::size_t criterion,
                                                        std::size_t limb) const {
  const std::vector<std::int64_t>& ids = coordinates_->limbs[limb];
  std::vector<const std::vector<double>*> out;
  auto add = [&](std::int64_t id) {
    if (auto it = coordinates_->at.find(id); it != coordinates_->at.end()) out.push_back(&it->second);
  };
  if (criterion == 0)
    for (std::int64_t id : ids)
      if (coordinates_->learned.count(id)) add(id);
  if (!out.empty() || ids.empty()) return out;
  // The hidden ideal: an imagined element where there are any.
  std::vector<std::int64_t> imagined;
  for (std::int64_t id : ids)
    if (!coordinates_->learned.count(id)) imagined.push_back(id);
  const std::vector<std::int64_t>& from = imagined.empty() ? ids : imagined;
  const std::uint64_t h = SplitMix(seed_ ^ SplitMix(0x6964656131ull + criterion * 131 + limb));
  add(from[h % from.size()]);
  return out;
}

std::optional<double> Taste::SquaredDistance(const std::vector<const std::vector<double>*>& targets,
                                             const std::vector<double>& at) {
  std::optional<double> nearest;
  for (const std::vector<double>* to : targets) {
    if (to->size() != at.size() || at.empty()) continue;
    double d2 = 0.0;
    for (std::size_t j = 0; j < at.size(); ++j) d2 += (at[j] - (*to)[j]) * (at[j] - (*to)[j]);
    d2 /= static_cast<double>(at.size());
    if (!nearest || d2 < *nearest) nearest = d2;
  }
  return nearest;
}

double Taste::Liking(std::size_t criterion, std::size_t limb, std::int64_t element) const {
  if (likings_ && criterion < likings_->size() && limb < (*likings_)[criterion].size())
    if (auto it = (*likings_)[criterion][limb].find(element);
        it != (*likings_)[criterion][limb].end())
      return it->second;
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
      own_(SplitMix(seed ^ 0x6f776e7461737465ull), panel.coordinates()),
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

Taste PanelTaste(std::uint64_t seed, std::shared_ptr<const ElementCoordinates> coordinates) {
  return Taste(SplitMix(seed), std::move(coordinates));
}

std::vector<SimulatedEvaluator> SimulatedPanel(
    int count, std::uint64_t seed, EvaluatorProfile base, double bias_spread,
    std::shared_ptr<const ElementCoordinates> coordinates) {
  const Taste taste = PanelTaste(seed, std::move(coordinates));
  std::vector<SimulatedEvaluator> panel;
  for (int i = 0; i < count; ++i) {
    EvaluatorProfile p = base;
    p.bias = count > 1 ? bias_spread * (2.0 * i / (count - 1) - 1.0) : 0.0;
    panel.emplace_back(taste, p, SplitMix(seed + 1 + static_cast<std::uint64_t>(i)));
  }
  return panel;
}

}  // namespace odori::bots
