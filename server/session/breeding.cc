#include "server/session/breeding.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <utility>

namespace odori::session {
namespace {

// For stable sorts, best first: equal fitness keeps the earlier genome first.
bool FitterFirst(const Scored& a, const Scored& b) { return a.fitness > b.fitness; }

// What the machine rates a genome at its most hopeful: prediction plus spread, averaged over
// the criteria (-infinity when it cannot estimate it).
double UpperBound(const MachineRouting& machine, const Genome& genome) {
  const auto e = machine.scorer().Estimate(genome);
  if (!e) return -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t c = 0; c < e->mean.size(); ++c) sum += e->mean[c] + e->spread[c];
  return sum / static_cast<double>(e->mean.size());
}

// How many limbs a varied generation's candidates differ in from each other: half the evolving
// limbs (at least one).
std::size_t ApartLimbs(const EvolutionSettings& settings) {
  return std::max<std::size_t>(1, (settings.evolving.size() + 1) / 2);
}

// Whether `g` differs from every genome of `chosen` in at least `apart` limbs.
bool FarFromAll(const Genome& g, const std::vector<Genome>& chosen, std::size_t apart) {
  for (const Genome& c : chosen) {
    std::size_t differ = 0;
    for (std::size_t l = 0; l < g.size() && l < c.size(); ++l) differ += g[l] != c[l] ? 1 : 0;
    if (differ < apart) return false;
  }
  return true;
}

// Appends to `chosen`, up to `size`, the genomes of `order` (best first) not `taken`, each
// differing from every one chosen in at least `apart` limbs, and fewer, down to one, only as
// they run out.
void TakeApart(const std::vector<const Genome*>& order, std::size_t apart, std::size_t size,
               std::vector<Genome>* chosen, std::set<Genome>* taken) {
  for (;; --apart) {
    for (const Genome* g : order)
      if (chosen->size() < size && !taken->count(*g) && FarFromAll(*g, *chosen, apart)) {
        taken->insert(*g);
        chosen->push_back(*g);
      }
    if (chosen->size() >= size || apart <= 1) return;
  }
}

// Sessions journaled before `ahead`: the elite, then the highest bounds of one bred pool.
std::vector<Genome> ChooseFromOnePool(const space::DanceSpace& space,
                                      const std::vector<Scored>& scored,
                                      const EvolutionSettings& settings,
                                      const MachineRouting& machine, Random* random) {
  EvolutionSettings wide = settings;
  wide.population = settings.population * machine.config().pool;
  std::vector<Genome> bred = NextGeneration(space, scored, wide, random);
  // The elite stay as evolution made them (first); the rest are ranked by the upper bound, so
  // that the machine's doubt is explored rather than avoided.
  const std::size_t elite =
      std::min<std::size_t>(static_cast<std::size_t>(settings.elite), bred.size());
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = elite; i < bred.size(); ++i)
    ranked.emplace_back(-UpperBound(machine, bred[i]), i);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Genome> chosen(bred.begin(), bred.begin() + static_cast<std::ptrdiff_t>(elite));
  for (const auto& [bound, i] : ranked) {
    if (chosen.size() >= static_cast<std::size_t>(settings.population)) break;
    chosen.push_back(std::move(bred[i]));
  }
  return chosen;
}

// The elite, then genomes bred `ahead` generations on the machine's bounds and one step away,
// in turn.
std::vector<Genome> ChooseBredAhead(const space::DanceSpace& space,
                                    const std::vector<Scored>& scored,
                                    const EvolutionSettings& settings,
                                    const MachineRouting& machine, bool varied, Random* random) {
  EvolutionSettings wide = settings;
  wide.population = settings.population * machine.config().pool;
  const auto population = static_cast<std::size_t>(settings.population);
  // Generations bred ahead: evolution goes on with the machine's bound as fitness, each keeping
  // the population it rates highest, so that what people see has come several steps from what
  // they scored.
  std::map<Genome, double> bred;  // every genome bred ahead, with its bound
  std::vector<Scored> parents = scored, first;
  for (int r = 0; r <= machine.config().ahead; ++r) {
    std::vector<Scored> next;
    for (Genome& g : NextGeneration(space, parents, wide, random)) {
      auto [it, added] = bred.emplace(g, 0.0);
      if (added) it->second = UpperBound(machine, it->first);
      next.push_back({std::move(g), it->second});
    }
    if (r == 0) first = next;  // one step from what people scored
    std::stable_sort(next.begin(), next.end(), FitterFirst);
    next.resize(std::min(next.size(), population));
    parents = std::move(next);
  }
  // Shown: the elite as people scored them; then, in turn, the best of everything bred ahead
  // and the best one step away, so that a machine that is wrong far off does not take the whole
  // search with it; never a genome people have scored already.
  std::vector<Genome> chosen;
  std::set<Genome> taken;
  std::vector<Scored> by_panel = scored;
  std::stable_sort(by_panel.begin(), by_panel.end(), FitterFirst);
  // With `elite_by_people`, the elite are the best genomes people ever scored, so that the
  // machine's hopeful estimates of its own choices never push out what people liked best.
  if (machine.config().elite_by_people)
    for (Genome& g : machine.BestScoredByPeople(static_cast<std::size_t>(settings.elite)))
      if (taken.insert(g).second) chosen.push_back(std::move(g));
  for (const Scored& s : by_panel)
    if (chosen.size() < static_cast<std::size_t>(settings.elite) && taken.insert(s.genome).second)
      chosen.push_back(s.genome);
  std::vector<std::pair<double, const Genome*>> far, near;
  for (const auto& [g, b] : bred)
    if (!machine.HasSample(g)) far.emplace_back(b, &g);
  for (const Scored& f : first)
    if (!machine.HasSample(f.genome)) near.emplace_back(f.fitness, &f.genome);
  for (auto* list : {&far, &near})
    std::stable_sort(list->begin(), list->end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
  // A varied generation takes only genomes that differ from every one chosen in at least
  // `apart` limbs, from half the evolving limbs down to one as the lists run dry, so that a
  // panel that could not tell the last ones apart sees candidates it can.
  std::size_t apart = varied ? ApartLimbs(settings) : 0;
  auto far_enough = [&](const Genome& g) { return FarFromAll(g, chosen, apart); };
  auto next_of = [&](const auto& list, std::size_t* k) -> const Genome* {
    for (std::size_t at = *k; at < list.size(); ++at) {
      const Genome& g = *list[at].second;
      if (taken.count(g) || !far_enough(g)) continue;
      if (at == *k) ++*k;  // the lists are passed over in order; skipped ones stay for later
      return &g;
    }
    return nullptr;
  };
  for (std::size_t i = 0, j = 0; chosen.size() < population;) {
    const Genome* g = chosen.size() % 2 == 1 ? next_of(near, &j) : nullptr;
    if (!g) g = next_of(far, &i);
    if (!g) g = next_of(near, &j);
    if (!g && apart > 0) {
      --apart;
      continue;
    }
    if (!g) break;
    taken.insert(*g);
    chosen.push_back(*g);
  }
  // Should too few new genomes have been bred, evolution's own fill the rest.
  if (chosen.size() < population)
    for (Genome& g : NextGeneration(space, scored, settings, random))
      if (chosen.size() < population && taken.insert(g).second) chosen.push_back(std::move(g));
  return chosen;
}

}  // namespace

std::vector<Genome> BreedNextGeneration(const space::DanceSpace& space,
                                        const std::vector<Scored>& scored,
                                        const EvolutionSettings& settings,
                                        const MachineRouting* machine, Random* random) {
  // A panel that could not tell the last candidates apart is shown half as many (unless the
  // machine scores most of them), bred with mutation twice as likely and reaching four times
  // as far.
  const bool varied = machine && machine->varying();
  EvolutionSettings bred = settings;
  if (varied) {
    bred.population =
        std::min(settings.population, std::max(settings.elite + 2, settings.population / 2));
    // People audit the same few candidates of a trusted machine's generation however many it
    // has, so with `full_when_trusted` only an untrusted one is made smaller.
    if (machine->config().full_when_trusted && machine->trusted_next())
      bred.population = settings.population;
    bred.mutation = std::min(1.0, 2.0 * settings.mutation);
    bred.neighbours = 4 * settings.neighbours;
  }
  // The machine has learned once it has two samples (at the end of the generation just scored).
  const int pool = machine ? machine->config().pool : 1;
  std::vector<Genome> next =
      pool <= 1 || machine->samples() < 2 ? NextGeneration(space, scored, bred, random)
      : machine->config().ahead > 0 ? ChooseBredAhead(space, scored, bred, *machine, varied, random)
                                    : ChooseFromOnePool(space, scored, bred, *machine, random);
  if (!varied) return next;
  // Half of what follows the elite gives way to children certain to be mutated, on a limb among
  // its 32 times as many nearest elements: contrast the panel can see again, and a way out of
  // where the machine's model has settled.
  const auto elite = std::min<std::size_t>(static_cast<std::size_t>(settings.elite), next.size());
  const std::size_t keep = elite + (next.size() - elite + 1) / 2;
  EvolutionSettings wild = bred;
  wild.elite = 0;
  wild.mutation = 1.0;
  wild.neighbours = 32 * settings.neighbours;
  std::set<Genome> taken(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(keep));
  std::vector<Genome> spare(next.begin() + static_cast<std::ptrdiff_t>(keep), next.end());
  next.resize(keep);
  const int screen = machine->config().screen;
  if (screen > 0) {
    // Far children are cheap for the machine and dear for people: `screen` times as many are
    // bred, each with an element from anywhere in its limb, and those the machine rates
    // highest at their most hopeful are shown, apart from each other.
    wild.population = bred.population * screen;
    wild.anywhere = true;
    std::vector<Genome> far = NextGeneration(space, scored, wild, random);
    std::vector<std::pair<double, std::size_t>> ranked;
    for (std::size_t i = 0; i < far.size(); ++i)
      if (!taken.count(far[i]) && !machine->HasSample(far[i]))
        ranked.emplace_back(-UpperBound(*machine, far[i]), i);
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<const Genome*> order;
    for (const auto& [bound, i] : ranked) order.push_back(&far[i]);
    TakeApart(order, ApartLimbs(settings), static_cast<std::size_t>(bred.population), &next,
              &taken);
  }
  for (Genome& g : NextGeneration(space, scored, wild, random))
    if (next.size() < static_cast<std::size_t>(bred.population) && taken.insert(g).second)
      next.push_back(std::move(g));
  for (Genome& g : spare)  // should the space allow too few far children
    if (next.size() < static_cast<std::size_t>(bred.population) && taken.insert(g).second)
      next.push_back(std::move(g));
  return next;
}

}  // namespace odori::session
