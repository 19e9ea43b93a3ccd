#include "server/session/evolution.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <string>

namespace odori::session {
namespace {

using space::Constraint;
using space::ElementId;
using space::ElementTable;
using space::Origin;

bool Allowed(const space::Limb& limb, const ElementTable& table, std::size_t row,
             std::int64_t below_id) {
  if (below_id > 0 && table.id(row) >= below_id) return false;
  return limb.constraint == Constraint::kFree || table.origin(row) == Origin::kLearned;
}

// Rows of the limb's elements the limb may take.
std::vector<std::size_t> EligibleRows(const space::DanceSpace& space, int limb,
                                      std::int64_t below_id) {
  const ElementTable& table = space.elements(limb);
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < table.size(); ++r)
    if (Allowed(space.limbs()[limb], table, r, below_id)) rows.push_back(r);
  return rows;
}

// Draws until a genome is new and admissible, `tries` times at most; then takes the last
// admissible draw even if it repeats one, or `fallback` (admissible) when none was.
template <class Draw>
Genome Distinct(std::set<Genome>* seen, int tries, const CandidateScreen& admissible,
                const Genome& fallback, Draw draw) {
  std::optional<Genome> last;
  for (int t = 0; t < tries; ++t) {
    Genome g = draw();
    if (admissible && !admissible(g)) continue;
    const bool fresh = !seen->count(g);
    last = std::move(g);
    if (fresh) break;
  }
  Genome g = last ? std::move(*last) : fallback;
  seen->insert(g);
  return g;
}

constexpr int kTries = 32;

}  // namespace

Result<void> ValidateSettings(const space::DanceSpace& space, const space::Posture& base,
                              const EvolutionSettings& s) {
  const int limbs = static_cast<int>(space.limbs().size());
  if (s.evolving.empty()) return Error{"evolving limbs", "at least one limb must evolve"};
  std::set<int> seen;
  for (int l : s.evolving) {
    if (l < 0 || l >= limbs)
      return Error{"evolving limbs", "limb index " + std::to_string(l) + " is not in the space"};
    if (!seen.insert(l).second)
      return Error{"evolving limbs", "limb " + space.limbs()[l].name + " is named twice"};
    if (EligibleRows(space, l, s.below_id).empty())
      return Error{"limb " + space.limbs()[l].name,
                   space.limbs()[l].constraint == Constraint::kConstrained
                       ? "is constrained to learned elements and has none"
                       : "has no elements"};
  }
  if (s.population < 2) return Error{"population", "must be at least 2"};
  if (s.elite < 0 || s.elite >= s.population)
    return Error{"elite", "must be from 0 to population - 1"};
  if (s.tournament < 1) return Error{"tournament", "must be at least 1"};
  if (!(s.crossover >= 0 && s.crossover <= 1)) return Error{"crossover", "must be in [0, 1]"};
  if (!(s.mutation >= 0 && s.mutation <= 1)) return Error{"mutation", "must be in [0, 1]"};
  if (s.neighbours < 1) return Error{"neighbours", "must be at least 1"};
  if (static_cast<int>(base.elements.size()) != limbs)
    return Error{"base posture " + std::to_string(base.id),
                 "has " + std::to_string(base.elements.size()) + " elements for " +
                     std::to_string(limbs) + " limbs"};
  for (int l = 0; l < limbs; ++l)
    if (space.elements(l).FindRow(base.elements[l]) < 0)
      return Error{"base posture " + std::to_string(base.id),
                   "names element " + std::to_string(base.elements[l]) + " that limb " +
                       space.limbs()[l].name + " does not have"};
  return {};
}

std::vector<Genome> InitialPopulation(const space::DanceSpace& space, const space::Posture& base,
                                      const EvolutionSettings& s, Random* random) {
  std::vector<std::vector<std::size_t>> eligible(space.limbs().size());
  for (int l : s.evolving) eligible[l] = EligibleRows(space, l, s.below_id);
  std::set<Genome> seen;
  std::vector<Genome> out;
  out.push_back(base.elements);
  seen.insert(base.elements);
  while (static_cast<int>(out.size()) < s.population) {
    out.push_back(Distinct(&seen, kTries, s.admissible, base.elements, [&] {
      Genome g = base.elements;
      for (int l : s.evolving) {
        const auto& rows = eligible[l];
        g[l] = space.elements(l).id(rows[random->Below(rows.size())]);
      }
      return g;
    }));
  }
  return out;
}

std::vector<ElementId> NearestElements(const space::DanceSpace& space, int limb, ElementId element,
                                       int count, std::int64_t below_id) {
  const ElementTable& table = space.elements(limb);
  const std::int64_t row = table.FindRow(element);
  if (row < 0 || count <= 0) return {};
  const auto origin = table.values(static_cast<std::size_t>(row));
  std::vector<std::pair<double, std::size_t>> distances;
  for (std::size_t r = 0; r < table.size(); ++r) {
    if (static_cast<std::int64_t>(r) == row || !Allowed(space.limbs()[limb], table, r, below_id))
      continue;
    const auto v = table.values(r);
    double d = 0.0;
    for (std::size_t j = 0; j < v.size(); ++j) d += (v[j] - origin[j]) * (v[j] - origin[j]);
    distances.emplace_back(d, r);
  }
  const std::size_t k = std::min(distances.size(), static_cast<std::size_t>(count));
  // Ties broken by row, so the answer is the same everywhere.
  std::partial_sort(distances.begin(), distances.begin() + static_cast<std::ptrdiff_t>(k),
                    distances.end());
  std::vector<ElementId> out;
  for (std::size_t i = 0; i < k; ++i) out.push_back(table.id(distances[i].second));
  return out;
}

std::vector<Genome> NextGeneration(const space::DanceSpace& space,
                                   const std::vector<Scored>& scored, const EvolutionSettings& s,
                                   Random* random) {
  ODORI_CHECK(!scored.empty());
  // Best first; equal fitness keeps the earlier genome first.
  std::vector<std::size_t> rank(scored.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) {
    return scored[a].fitness > scored[b].fitness;
  });
  std::set<Genome> seen;
  std::vector<Genome> out;
  for (int e = 0; e < s.elite && e < static_cast<int>(rank.size()); ++e) {
    if (!seen.insert(scored[rank[e]].genome).second) continue;
    out.push_back(scored[rank[e]].genome);
  }
  std::map<int, std::vector<std::size_t>> anywhere;  // with `anywhere`: each limb's rows
  if (s.anywhere)
    for (int l : s.evolving) anywhere[l] = EligibleRows(space, l, s.below_id);
  auto tournament = [&]() -> const Genome& {
    std::size_t best = random->Below(scored.size());
    for (int t = 1; t < s.tournament; ++t) {
      const std::size_t other = random->Below(scored.size());
      if (scored[other].fitness > scored[best].fitness) best = other;
    }
    return scored[best].genome;
  };
  while (static_cast<int>(out.size()) < s.population) {
    out.push_back(Distinct(&seen, kTries, s.admissible, scored[rank.front()].genome, [&] {
      Genome child = tournament();
      if (random->Unit() < s.crossover) {
        const Genome& other = tournament();
        for (int l : s.evolving)
          if (random->Below(2)) child[l] = other[l];
      }
      // A child identical to one already made is mutated whatever the odds, so that the
      // population keeps exploring.
      if (random->Unit() < s.mutation || seen.count(child)) {
        const int l = s.evolving[random->Below(s.evolving.size())];
        if (s.anywhere) {
          const std::vector<std::size_t>& rows = anywhere[l];
          if (!rows.empty()) child[l] = space.elements(l).id(rows[random->Below(rows.size())]);
          return child;
        }
        const auto near = s.neighbours_known
                              ? s.neighbours_known->Of(space, l, child[l], s.neighbours, s.below_id)
                              : NearestElements(space, l, child[l], s.neighbours, s.below_id);
        if (!near.empty()) child[l] = near[random->Below(near.size())];
      }
      return child;
    }));
  }
  return out;
}

std::vector<ElementId> NeighbourCache::Of(const space::DanceSpace& space, int limb,
                                          ElementId element, int count, std::int64_t below_id) {
  const auto key = std::make_tuple(limb, element, count, below_id);
  {
    const std::lock_guard lock(mutex_);
    if (auto it = known_.find(key); it != known_.end()) return it->second;
  }
  std::vector<ElementId> near = NearestElements(space, limb, element, count, below_id);
  const std::lock_guard lock(mutex_);
  return known_.emplace(key, std::move(near)).first->second;
}

std::vector<std::size_t> ShuffledOrder(std::size_t n, Random* random) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[random->Below(i)]);
  return order;
}

}  // namespace odori::session
