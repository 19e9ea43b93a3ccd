#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "server/session/evolution.h"
#include "server/session/panel_score.h"
#include "server/space/imagination.h"
#include "tests/server/space/test_space.h"

namespace odori::session {
namespace {

using space::DanceSpace;
using space::Origin;

TEST(PanelScoreTest, TheHighestAndLowestAreDropped) {
  const std::vector<int> four = {10, 5, 1, 6};
  PanelScore p = Aggregate(four);
  EXPECT_DOUBLE_EQ(p.final, 5.5);
  EXPECT_DOUBLE_EQ(p.mean, 5.5);
  EXPECT_EQ(p.count, 4);
  EXPECT_EQ(p.min, 1);
  EXPECT_EQ(p.max, 10);
  EXPECT_NEAR(p.spread, 3.696846, 1e-6);
  // Ten experts, as in the paper: only one 10 and one 2 are dropped.
  const std::vector<int> ten = {7, 8, 10, 7, 2, 6, 8, 10, 7, 9};
  p = Aggregate(ten);
  EXPECT_DOUBLE_EQ(p.final, (7 + 8 + 7 + 6 + 8 + 10 + 7 + 9) / 8.0);
  // Below three scores: the plain mean.
  const std::vector<int> two = {9, 6};
  EXPECT_DOUBLE_EQ(Aggregate(two).final, 7.5);
  const std::vector<int> one = {4};
  EXPECT_DOUBLE_EQ(Aggregate(one).final, 4.0);
  EXPECT_DOUBLE_EQ(Aggregate(one).spread, 0.0);
  const std::vector<int> same = {3, 3, 3};
  EXPECT_DOUBLE_EQ(Aggregate(same).final, 3.0);
}

// The bundled space, learned, with imagined elements on the free limbs (L1 head, L2 arms); L3
// (legs) is constrained to learned elements.
const DanceSpace& Space() {
  static const DanceSpace space = [] {
    DanceSpace s = space::testing::LearnedBundledSpace();
    space::Imagine(&s, &space::testing::BundledCase().robot.couplings, {});
    return s;
  }();
  return space;
}

EvolutionSettings AllLimbs() {
  EvolutionSettings s;
  s.evolving = {0, 1, 2};
  s.population = 16;
  s.elite = 2;
  return s;
}

const space::Posture& Base() { return Space().postures().front(); }

TEST(EvolutionTest, SettingsAreChecked) {
  EXPECT_TRUE(ValidateSettings(Space(), Base(), AllLimbs()).ok());
  EvolutionSettings s = AllLimbs();
  s.evolving = {1, 1};
  auto r = ValidateSettings(Space(), Base(), s);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("twice"), std::string::npos);
  s = AllLimbs();
  s.evolving = {5};
  EXPECT_FALSE(ValidateSettings(Space(), Base(), s).ok());
  s = AllLimbs();
  s.elite = s.population;
  EXPECT_EQ(ValidateSettings(Space(), Base(), s).error().where, "elite");
  s = AllLimbs();
  s.mutation = 1.5;
  EXPECT_EQ(ValidateSettings(Space(), Base(), s).error().where, "mutation");
  space::Posture broken = Base();
  broken.elements.pop_back();
  EXPECT_FALSE(ValidateSettings(Space(), broken, AllLimbs()).ok());
}

// Every genome respects its limbs: non-evolving limbs keep the base's element, constrained
// limbs take learned elements only.
void ExpectValid(const std::vector<Genome>& population, const EvolutionSettings& s) {
  for (const Genome& g : population) {
    ASSERT_EQ(g.size(), Space().limbs().size());
    for (int l = 0; l < static_cast<int>(g.size()); ++l) {
      const bool evolving = std::count(s.evolving.begin(), s.evolving.end(), l) > 0;
      if (!evolving) {
        EXPECT_EQ(g[l], Base().elements[l]) << "limb " << l;
      }
      const std::int64_t row = Space().elements(l).FindRow(g[l]);
      ASSERT_GE(row, 0) << "limb " << l;
      if (Space().limbs()[l].constraint == space::Constraint::kConstrained) {
        EXPECT_EQ(Space().elements(l).origin(static_cast<std::size_t>(row)), Origin::kLearned);
      }
    }
  }
}

TEST(EvolutionTest, InitialPopulationStartsFromTheBasePosture) {
  EvolutionSettings s = AllLimbs();
  s.evolving = {1, 2};  // the head keeps the base posture's element
  Random random(5);
  const auto population = InitialPopulation(Space(), Base(), s, &random);
  ASSERT_EQ(population.size(), 16u);
  EXPECT_EQ(population[0], Base().elements);
  ExpectValid(population, s);
  EXPECT_EQ(std::set<Genome>(population.begin(), population.end()).size(), population.size());
}

TEST(EvolutionTest, SameSeedSameSessionOtherSeedOtherSession) {
  auto run = [](std::uint64_t seed) {
    Random random(seed);
    std::vector<Genome> population = InitialPopulation(Space(), Base(), AllLimbs(), &random);
    for (int generation = 0; generation < 3; ++generation) {
      std::vector<Scored> scored;
      for (std::size_t i = 0; i < population.size(); ++i)
        scored.push_back({population[i], static_cast<double>((i * 7) % 10)});
      population = NextGeneration(Space(), scored, AllLimbs(), &random);
    }
    return population;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(EvolutionTest, EliteSurvivesAndChildrenRespectTheirLimbs) {
  EvolutionSettings s = AllLimbs();
  Random random(9);
  const auto population = InitialPopulation(Space(), Base(), s, &random);
  std::vector<Scored> scored;
  for (std::size_t i = 0; i < population.size(); ++i)
    scored.push_back({population[i], i == 5 ? 9.5 : (i == 11 ? 9.0 : 3.0)});
  const auto next = NextGeneration(Space(), scored, s, &random);
  ASSERT_EQ(next.size(), 16u);
  EXPECT_EQ(next[0], population[5]);
  EXPECT_EQ(next[1], population[11]);
  ExpectValid(next, s);
  EXPECT_EQ(std::set<Genome>(next.begin(), next.end()).size(), next.size());
}

TEST(EvolutionTest, SelectionFollowsTheScores) {
  // Fitness: how many limbs carry their first learned element. Evolution must raise it.
  EvolutionSettings s = AllLimbs();
  s.population = 20;
  s.elite = 0;  // progress must come from the tournaments alone
  Random random(3);
  auto fitness = [](const Genome& g) {
    double f = 0;
    for (int l = 0; l < static_cast<int>(g.size()); ++l) f += g[l] == Space().elements(l).id(0);
    return f;
  };
  std::vector<Genome> population = InitialPopulation(Space(), Base(), s, &random);
  auto mean = [&](const std::vector<Genome>& p) {
    double sum = 0;
    for (const Genome& g : p) sum += fitness(g);
    return sum / static_cast<double>(p.size());
  };
  const double first = mean(population);
  for (int generation = 0; generation < 8; ++generation) {
    std::vector<Scored> scored;
    for (const Genome& g : population) scored.push_back({g, fitness(g)});
    population = NextGeneration(Space(), scored, s, &random);
  }
  EXPECT_GT(mean(population), first + 0.5);
}

TEST(EvolutionTest, AMutantDiffersFromItsParentInOneLimbByANearNeighbour) {
  EvolutionSettings s = AllLimbs();
  s.elite = 0;
  s.crossover = 0.0;
  s.mutation = 1.0;
  Random random(13);
  const auto parents = InitialPopulation(Space(), Base(), s, &random);
  std::vector<Scored> scored;
  for (const Genome& g : parents) scored.push_back({g, 1.0});
  for (const Genome& child : NextGeneration(Space(), scored, s, &random)) {
    bool explained = false;
    for (const Genome& parent : parents) {
      int differing = -1, count = 0;
      for (int l = 0; l < static_cast<int>(child.size()); ++l)
        if (child[l] != parent[l]) differing = l, ++count;
      if (count != 1) continue;
      const auto near = NearestElements(Space(), differing, parent[differing], s.neighbours);
      explained = explained || std::count(near.begin(), near.end(), child[differing]) > 0;
    }
    EXPECT_TRUE(explained);
  }
}

TEST(EvolutionTest, AMutantFromAnywhereReachesBeyondTheNearNeighbours) {
  EvolutionSettings s = AllLimbs();
  s.elite = 0;
  s.crossover = 0.0;
  s.mutation = 1.0;
  s.anywhere = true;
  s.population = 40;
  Random random(13);
  const auto parents = InitialPopulation(Space(), Base(), s, &random);
  std::vector<Scored> scored;
  for (const Genome& g : parents) scored.push_back({g, 1.0});
  int far = 0;
  for (const Genome& child : NextGeneration(Space(), scored, s, &random)) {
    bool near_some_parent = false;
    for (const Genome& parent : parents) {
      int differing = -1, count = 0;
      for (int l = 0; l < static_cast<int>(child.size()); ++l)
        if (child[l] != parent[l]) differing = l, ++count;
      if (count > 1) continue;
      if (count == 0) {
        near_some_parent = true;
        continue;
      }
      const auto near = NearestElements(Space(), differing, parent[differing], 8);
      near_some_parent =
          near_some_parent || std::count(near.begin(), near.end(), child[differing]) > 0;
    }
    far += near_some_parent ? 0 : 1;
  }
  EXPECT_GT(far, 0) << "some mutants take an element none of the eight nearest";
}

TEST(EvolutionTest, MutationsPickNearNeighbours) {
  const int limb = 1;
  const space::ElementId element = Space().elements(limb).id(0);
  const auto near = NearestElements(Space(), limb, element, 5);
  ASSERT_EQ(near.size(), 5u);
  EXPECT_EQ(std::count(near.begin(), near.end(), element), 0);
  auto distance = [&](space::ElementId id) {
    const auto a = Space().elements(limb).values(0);
    const auto b =
        Space().elements(limb).values(static_cast<std::size_t>(Space().elements(limb).FindRow(id)));
    double d = 0;
    for (std::size_t j = 0; j < a.size(); ++j) d += (a[j] - b[j]) * (a[j] - b[j]);
    return d;
  };
  for (std::size_t i = 1; i < near.size(); ++i) EXPECT_LE(distance(near[i - 1]), distance(near[i]));
  // No other element of the limb is closer than the fifth.
  for (std::size_t r = 1; r < Space().elements(limb).size(); ++r) {
    const space::ElementId id = Space().elements(limb).id(r);
    if (std::count(near.begin(), near.end(), id)) continue;
    EXPECT_GE(distance(id), distance(near.back()));
  }
  // A constrained limb's neighbours are learned.
  for (space::ElementId id : NearestElements(Space(), 2, Space().elements(2).id(0), 10)) {
    const auto row = static_cast<std::size_t>(Space().elements(2).FindRow(id));
    EXPECT_EQ(Space().elements(2).origin(row), Origin::kLearned);
  }
}

TEST(EvolutionTest, RememberedNeighboursBreedExactlyWhatWorkedOutOnesDo) {
  NeighbourCache known;
  const space::ElementId element = Space().elements(1).id(3);
  EXPECT_EQ(known.Of(Space(), 1, element, 5, 0), NearestElements(Space(), 1, element, 5));
  EXPECT_EQ(known.Of(Space(), 1, element, 5, 0), NearestElements(Space(), 1, element, 5))
      << "asked again, from what it remembers";
  EXPECT_EQ(known.Of(Space(), 1, element, 2, 0), NearestElements(Space(), 1, element, 2))
      << "another count is another question";
  auto breed = [](bool remember) {
    EvolutionSettings s = AllLimbs();
    if (remember) s.neighbours_known = std::make_shared<NeighbourCache>();
    Random random(5);
    std::vector<Genome> population = InitialPopulation(Space(), Base(), s, &random);
    for (int generation = 0; generation < 6; ++generation) {
      std::vector<Scored> scored;
      for (const Genome& g : population) scored.push_back({g, static_cast<double>(g[0] % 5)});
      population = NextGeneration(Space(), scored, s, &random);
    }
    return population;
  };
  EXPECT_EQ(breed(true), breed(false));
}

TEST(EvolutionTest, ConstrainedLimbsNeverTakeImaginedElements) {
  // A legs element that is imagined (say, imported from another space): never a candidate.
  DanceSpace space = Space();
  const int legs = 2;
  ASSERT_EQ(space.limbs()[legs].constraint, space::Constraint::kConstrained);
  const space::ElementTable& table = space.elements(legs);
  std::vector<double> values(table.values(0).begin(), table.values(0).end());
  values[0] += 1.0;  // the nearest element to learned row 0
  const space::ElementId imagined = space.NextId();
  const std::vector<space::JointChange> change = {{0, 1.0}};
  space.mutable_elements(legs).AppendImagined(imagined, values, table.id(0), change);
  const auto near = NearestElements(space, legs, table.id(0), 3);
  EXPECT_EQ(std::count(near.begin(), near.end(), imagined), 0);
  EvolutionSettings s = AllLimbs();
  s.mutation = 1.0;
  Random random(21);
  std::vector<Genome> population = InitialPopulation(space, Base(), s, &random);
  for (int generation = 0; generation < 5; ++generation) {
    for (const Genome& g : population) EXPECT_NE(g[legs], imagined);
    std::vector<Scored> scored;
    for (const Genome& g : population) scored.push_back({g, 1.0});
    population = NextGeneration(space, scored, s, &random);
  }
}

TEST(EvolutionTest, EvaluatorOrdersArePermutations) {
  Random a(1), b(2);
  const auto x = ShuffledOrder(30, &a);
  const auto y = ShuffledOrder(30, &b);
  std::vector<std::size_t> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);
  EXPECT_NE(x, y);
  Random r(7);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(r.Below(3), 3u);
}

}  // namespace
}  // namespace odori::session
