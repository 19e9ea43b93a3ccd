#include "server/session/machine_trust.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "server/session/panel_agreement.h"
#include "server/session/random.h"

namespace odori::session {
namespace {

// A standard normal draw (Box-Muller) from the session's own generator.
double Normal(Random& random) {
  const double u = std::max(random.Unit(), 1e-12), v = random.Unit();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
}

double Rating(double x) { return std::clamp(std::round(x), 1.0, 10.0); }

// `n` candidates of true quality spread over the scale, rated by three members with noise
// `rater_noise` and predicted by a machine with noise `machine_noise`. The panel's final score
// is the mean after dropping the highest and the lowest: the middle rating.
std::vector<HeldOutItem> Items(int n, double rater_noise, double machine_noise, std::uint64_t seed,
                               double spread = 3.0) {
  Random random(seed);
  std::vector<HeldOutItem> items;
  for (int i = 0; i < n; ++i) {
    const double truth = 5.5 + spread * (2.0 * random.Unit() - 1.0);
    HeldOutItem item;
    std::vector<double> ratings;
    for (int r = 0; r < 3; ++r) {
      ratings.push_back(Rating(truth + rater_noise * Normal(random)));
      item.raters.push_back(ratings.back());
    }
    std::sort(ratings.begin(), ratings.end());
    item.panel = ratings[1];
    item.machine = truth + machine_noise * Normal(random);
    items.push_back(item);
  }
  return items;
}

TEST(MachineTrustTest, PairAgreementIsKrippendorffsAlpha) {
  const std::vector<HeldOutItem> items = Items(30, 1.5, 1.0, 7);
  RatingTable table;
  for (const HeldOutItem& i : items) table.push_back({i.panel, i.machine});
  const CriterionAgreement a = AgreementOn(items, 10);
  ASSERT_TRUE(a.machine && a.typical_rater);
  EXPECT_NEAR(*a.machine, *KrippendorffAlpha(table, AlphaMetric::kInterval), 1e-12);
  // The typical member: the median of each member against the mean of the other two.
  std::vector<double> members;
  for (int r = 0; r < 3; ++r) {
    RatingTable t;
    for (const HeldOutItem& i : items) {
      double others = 0;
      for (int o = 0; o < 3; ++o)
        if (o != r) others += *i.raters[o] / 2;
      t.push_back({*i.raters[r], others});
    }
    members.push_back(*KrippendorffAlpha(t, AlphaMetric::kInterval));
  }
  std::sort(members.begin(), members.end());
  EXPECT_NEAR(*a.typical_rater, members[1], 1e-12);
}

TEST(MachineTrustTest, AMachineBetterThanATypicalMemberIsTrusted) {
  const auto items = Items(40, 1.5, 0.5, 11);
  const TrustVerdict v = JudgeTrust({items, items}, false, TrustRule{}, 1);
  EXPECT_EQ(v.items, 40u);
  ASSERT_TRUE(v.machine && v.typical_rater);
  EXPECT_GT(*v.machine, *v.typical_rater);
  EXPECT_GE(v.confidence, 0.8);
  EXPECT_TRUE(v.trusted);
  EXPECT_FALSE(v.panel_indistinct);
}

TEST(MachineTrustTest, AMachineWorseThanATypicalMemberIsNot) {
  const auto items = Items(40, 0.7, 3.0, 12);
  const TrustVerdict v = JudgeTrust({items}, false, TrustRule{}, 1);
  ASSERT_TRUE(v.machine && v.typical_rater);
  EXPECT_LT(*v.machine, *v.typical_rater);
  EXPECT_LT(v.confidence, 0.2);
  EXPECT_FALSE(v.trusted);
  // And a trusted one that falls behind loses it.
  EXPECT_FALSE(JudgeTrust({items}, true, TrustRule{}, 1).trusted);
}

TEST(MachineTrustTest, EveryCriterionMustBeMet) {
  const auto good = Items(40, 1.5, 0.5, 13);
  const auto bad = Items(40, 0.7, 3.0, 14);
  EXPECT_FALSE(JudgeTrust({good, bad}, false, TrustRule{}, 1).trusted);
}

TEST(MachineTrustTest, FitnessItemsAreMeansOverTheCriteria) {
  const std::vector<HeldOutItem> retention{{6.0, 5.0, {6.0, 7.0, std::nullopt}}};
  const std::vector<HeldOutItem> innovation{{8.0, 4.0, {8.0, 4.0, 9.0}}};
  const std::vector<HeldOutItem> fitness = FitnessItems({retention, innovation});
  ASSERT_EQ(fitness.size(), 1u);
  EXPECT_DOUBLE_EQ(fitness[0].panel, 7.0);
  EXPECT_DOUBLE_EQ(fitness[0].machine, 4.5);
  ASSERT_EQ(fitness[0].raters.size(), 3u);
  EXPECT_EQ(fitness[0].raters[0], 7.0);
  EXPECT_EQ(fitness[0].raters[1], 5.5);
  // Who did not rate it on every criterion has no fitness of their own.
  EXPECT_FALSE(fitness[0].raters[2].has_value());
}

TEST(MachineTrustTest, OnFitnessErrorsThatCancelOverTheCriteriaDoNotCount) {
  // The machine knows each candidate's worth but misplaces it between the criteria: far off on
  // each, right on their mean, which is all that evolution selects by.
  Random random(17);
  std::vector<HeldOutItem> retention = Items(40, 1.5, 0.0, 17), innovation = retention;
  for (std::size_t i = 0; i < retention.size(); ++i) {
    const double error = 3.0 * Normal(random);
    retention[i].machine += error;
    innovation[i].machine -= error;
  }
  TrustRule each;
  EXPECT_FALSE(JudgeTrust({retention, innovation}, false, each, 1).trusted);
  TrustRule on_fitness;
  on_fitness.on_fitness = true;
  const TrustVerdict v = JudgeTrust({retention, innovation}, false, on_fitness, 1);
  EXPECT_TRUE(v.trusted);
  ASSERT_TRUE(v.fitness_machine && v.fitness_typical_rater && v.machine);
  EXPECT_GT(*v.fitness_machine, *v.fitness_typical_rater);
  // The measures of each criterion are still reported, the lowest over them.
  EXPECT_LT(*v.machine, *v.fitness_machine);
}

TEST(MachineTrustTest, OnFitnessAMachineWorseThanATypicalMemberIsNot) {
  const auto items = Items(40, 0.7, 3.0, 12);
  TrustRule on_fitness;
  on_fitness.on_fitness = true;
  EXPECT_FALSE(JudgeTrust({items, items}, false, on_fitness, 1).trusted);
  EXPECT_FALSE(JudgeTrust({items, items}, true, on_fitness, 1).trusted);
}

TEST(MachineTrustTest, ConfidenceBetweenTheThresholdsKeepsWhatIs) {
  // A machine about as good as a typical member: somewhere between the two thresholds.
  TrustRule rule;
  for (std::uint64_t seed = 20; seed < 60; ++seed) {
    const auto items = Items(40, 1.5, 1.2, seed);
    const TrustVerdict fresh = JudgeTrust({items}, false, rule, 3);
    if (fresh.confidence >= rule.keep_confidence && fresh.confidence < rule.gain_confidence) {
      EXPECT_FALSE(fresh.trusted);
      EXPECT_TRUE(JudgeTrust({items}, true, rule, 3).trusted);
      return;
    }
  }
  ADD_FAILURE() << "no seed gave a confidence between the thresholds";
}

TEST(MachineTrustTest, TooFewItemsDecideNothing) {
  const auto items = Items(12, 1.5, 0.2, 15);
  EXPECT_FALSE(JudgeTrust({items}, false, TrustRule{}, 1).trusted);
  EXPECT_TRUE(JudgeTrust({items}, true, TrustRule{}, 1).trusted);
  EXPECT_EQ(JudgeTrust({items}, false, TrustRule{}, 1).confidence, 0.0);
}

TEST(MachineTrustTest, APanelThatCannotTellCandidatesApartIsSaidSo) {
  // Near-identical candidates: the members' ratings are mostly their noise.
  const auto items = Items(40, 1.5, 1.0, 16, /*spread=*/0.2);
  const TrustVerdict v = JudgeTrust({items}, false, TrustRule{}, 1);
  ASSERT_TRUE(v.typical_rater);
  EXPECT_LT(*v.typical_rater, 0.2);
  EXPECT_TRUE(v.panel_indistinct);
}

TEST(MachineTrustTest, BeatingAnIndistinctPanelIsNoEvidenceWithTheFloor) {
  // Near-identical candidates and a machine that knows their truth: it beats members who are
  // mostly noise, but cannot itself agree with a final score that is mostly noise.
  TrustRule floor;
  floor.distinct_floor = true;
  for (std::uint64_t seed = 20; seed < 60; ++seed) {
    const auto items = Items(40, 1.5, 0.05, seed, /*spread=*/0.3);
    const TrustVerdict plain = JudgeTrust({items}, false, TrustRule{}, 3);
    if (!plain.trusted || !plain.panel_indistinct) continue;
    const TrustVerdict floored = JudgeTrust({items}, false, floor, 3);
    ASSERT_TRUE(floored.machine);
    EXPECT_LT(*floored.machine, floor.indistinct_below);
    EXPECT_FALSE(floored.trusted);
    EXPECT_LT(floored.confidence, plain.confidence);
    EXPECT_TRUE(floored.panel_indistinct);
    return;
  }
  ADD_FAILURE() << "no seed had the plain rule trust a machine against an indistinct panel";
}

TEST(MachineTrustTest, TheFloorChangesNothingOnADistinctPanel) {
  TrustRule floor;
  floor.distinct_floor = true;
  const auto items = Items(40, 1.5, 0.2, 14);
  const TrustVerdict plain = JudgeTrust({items}, false, TrustRule{}, 2);
  const TrustVerdict floored = JudgeTrust({items}, false, floor, 2);
  ASSERT_TRUE(plain.typical_rater);
  EXPECT_GE(*plain.typical_rater, 0.2);
  EXPECT_TRUE(plain.trusted);
  EXPECT_EQ(floored.trusted, plain.trusted);
}

TEST(MachineTrustTest, MembersWithTooFewSharedItemsDoNotCount) {
  auto items = Items(30, 1.0, 1.0, 17);
  for (std::size_t i = 5; i < items.size(); ++i) items[i].raters[2].reset();  // 5 shared
  for (std::size_t i = 0; i < items.size(); ++i) items[i].raters.resize(3);
  TrustRule rule;
  const CriterionAgreement a = AgreementOn(items, rule.min_rater_items);
  // Two members counted: the median is their mean.
  ASSERT_TRUE(a.typical_rater);
  std::vector<HeldOutItem> two = items;
  for (HeldOutItem& i : two) i.raters.resize(2);
  const CriterionAgreement b = AgreementOn(two, rule.min_rater_items);
  EXPECT_NE(*a.typical_rater,
            *b.typical_rater);  // the third's ratings still enter the others' means
}

TEST(MachineTrustTest, TheSameItemsAndSeedGiveTheSameVerdict) {
  const auto items = Items(40, 1.5, 1.2, 18);
  const TrustVerdict a = JudgeTrust({items}, false, TrustRule{}, 9);
  const TrustVerdict b = JudgeTrust({items}, false, TrustRule{}, 9);
  EXPECT_EQ(a.confidence, b.confidence);
  EXPECT_EQ(a.trusted, b.trusted);
}

}  // namespace
}  // namespace odori::session
