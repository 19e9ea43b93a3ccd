#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "server/learn/routine_learning.h"
#include "server/learn/routine_variety.h"
#include "server/learn/sarsa.h"
#include "server/learn/softmax.h"

namespace odori::learn {
namespace {

TEST(Sarsa, ConvergesOnAChainToTheDiscountedReward) {
  // 0 -> 1 -> 2 -> 3, reward 1 only on the last step: Q = gamma^2, gamma, 1.
  SarsaTable table({0.2, 0.9});
  const std::vector<PostureKey> chain = {0, 1, 2, 3};
  const std::vector<double> rewards = {0.0, 0.0, 1.0};
  for (int episode = 0; episode < 500; ++episode) LearnRoutine(&table, chain, rewards);
  EXPECT_NEAR(table.Q(2, 3), 1.0, 1e-6);
  EXPECT_NEAR(table.Q(1, 2), 0.9, 1e-6);
  EXPECT_NEAR(table.Q(0, 1), 0.81, 1e-6);
  EXPECT_DOUBLE_EQ(table.Return(2, 3), 500.0);
  EXPECT_DOUBLE_EQ(table.Return(0, 1), 0.0);
  EXPECT_EQ(table.size(), 3u);
}

TEST(Sarsa, OneUpdateFollowsTheRule) {
  SarsaTable table({0.5, 0.8});
  table.Update(7, 9, 2.0, std::nullopt);  // Q(7,9) = 0.5 * 2 = 1
  EXPECT_DOUBLE_EQ(table.Q(7, 9), 1.0);
  const double error = table.Update(5, 7, 1.0, 9);  // r + gamma Q(7,9) - 0 = 1.8
  EXPECT_DOUBLE_EQ(error, 1.8);
  EXPECT_DOUBLE_EQ(table.Q(5, 7), 0.9);
}

TEST(Softmax, WeightsAreBoltzmannAndStable) {
  const std::vector<double> q = {1.0, 2.0, 3.0};
  const auto w = BoltzmannWeights(q, 1.0);
  const double z = std::exp(1.0) + std::exp(2.0) + std::exp(3.0);
  EXPECT_NEAR(w[0], std::exp(1.0) / z, 1e-12);
  EXPECT_NEAR(w[2], std::exp(3.0) / z, 1e-12);
  const auto big = BoltzmannWeights(std::vector<double>{1000.0, 1001.0}, 0.01);  // no overflow
  EXPECT_NEAR(big[1], 1.0, 1e-12);
  const auto flat = BoltzmannWeights(q, 1e6);
  EXPECT_NEAR(flat[0], 1.0 / 3.0, 1e-5);
}

TEST(Softmax, ChoicesFollowTheWeights) {
  // Chi-square goodness of fit of 60,000 draws against the Boltzmann weights; the seed is fixed,
  // so the outcome is too. 13.82 is the 0.999 quantile with two degrees of freedom.
  const std::vector<double> q = {0.0, 0.5, 1.5};
  const double tau = 0.7;
  const auto w = BoltzmannWeights(q, tau);
  session::Random random(42);
  std::vector<double> counts(3, 0.0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) counts[SoftmaxChoice(q, tau, &random)] += 1.0;
  double chi2 = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = n * w[i];
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 13.82);
}

TEST(Softmax, RoutinesFollowLearnedValuesAndReplayBySeed) {
  SarsaTable table({0.5, 0.9});
  const std::vector<PostureKey> postures = {10, 11, 12, 13};
  // 10 -> 12 -> 13 has been rewarded; at a low temperature the routine takes it.
  for (int i = 0; i < 50; ++i)
    LearnRoutine(&table, std::vector<PostureKey>{10, 12, 13}, std::vector<double>{5.0, 5.0});
  RoutineSettings settings;
  settings.length = 3;
  settings.tau = 0.05;
  session::Random a(3), b(3);
  const auto routine = ComposeRoutine(table, 10, postures, settings, &a);
  EXPECT_EQ(routine, (std::vector<PostureKey>{10, 12, 13}));
  EXPECT_EQ(ComposeRoutine(table, 10, postures, settings, &b), routine);
  settings.length = 20;
  settings.tau = 1.0;
  const auto wander = ComposeRoutine(table, 11, postures, settings, &a);
  ASSERT_EQ(wander.size(), 20u);
  for (std::size_t i = 1; i < wander.size(); ++i) EXPECT_NE(wander[i], wander[i - 1]);
}

}  // namespace
}  // namespace odori::learn

namespace odori::learn {
namespace {

TEST(RoutineLearning, LearnsToDanceTheRewardedPosturesAndRepeatsBySeed) {
  // Five postures; moving onto 4 pays, onto anything else a little, and 4 -> 4 is not allowed:
  // the learned routine alternates 4 with the next best, 3.
  const std::vector<PostureKey> postures = {1, 2, 3, 4, 5};
  const StepReward reward = [](PostureKey, PostureKey to) {
    return to == 4 ? 1.0 : (to == 3 ? 0.5 : 0.0);
  };
  RoutineLearning settings;
  settings.routine.length = 9;
  settings.routine.tau = 0.1;
  settings.episodes = 600;
  settings.seed = 5;
  const LearnedRoutine learned = LearnAndCompose(0, postures, reward, settings);
  ASSERT_EQ(learned.postures.size(), 9u);
  EXPECT_EQ(learned.postures.front(), 0);
  const auto fours = std::count(learned.postures.begin(), learned.postures.end(), 4);
  EXPECT_GE(fours, 4) << "half the moves land on the best posture";
  EXPECT_NEAR(learned.last_return, 0.75, 0.05) << "4, 3, 4, 3, ...: the best a routine can do";
  EXPECT_GE(learned.last_return, learned.first_return);
  RoutineLearning untrained = settings;
  untrained.episodes = 0;  // Q is all zero: Softmax picks uniformly
  double random_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    untrained.seed = seed;
    for (double r : LearnAndCompose(0, postures, reward, untrained).rewards)
      random_sum += r / 160.0;
  }
  EXPECT_LT(random_sum, 0.5) << "without learning, about (1 + 0.5) / 4 per step";
  ASSERT_EQ(learned.rewards.size(), 8u);
  EXPECT_EQ(LearnAndCompose(0, postures, reward, settings).postures, learned.postures);
  settings.seed = 6;
  settings.routine.tau = 5.0;  // hot: close to uniform
  const LearnedRoutine hot = LearnAndCompose(0, postures, reward, settings);
  EXPECT_LT(hot.last_return, learned.last_return);
}

}  // namespace
}  // namespace odori::learn

namespace odori::learn {
namespace {

// The routine learned when moving onto 4 pays most and onto 3 next: with no repeat cost it
// alternates the two.
LearnedRoutine AlternatingCase(double repeat_cost, int length = 6) {
  const std::vector<PostureKey> postures = {1, 2, 3, 4, 5};
  const StepReward reward = [](PostureKey, PostureKey to) {
    return to == 4 ? 1.0 : (to == 3 ? 0.5 : (to == 5 ? 0.3 : 0.1));
  };
  RoutineLearning settings;
  settings.routine.length = length;
  settings.routine.tau = 0.2;
  settings.routine.repeat_cost = repeat_cost;
  settings.episodes = 400;
  settings.seed = 1;
  return LearnAndCompose(0, postures, reward, settings);
}

TEST(RoutineVariety, RepeatCostMakesRoutinesVaryAndZeroChangesNothing) {
  const LearnedRoutine plain = AlternatingCase(0.0);
  const RoutineVariety before = MeasureVariety(plain.postures);
  EXPECT_LE(before.distinct, 3) << "the start and the two best postures, back and forth";
  // A zero cost is today's composition: the same draws, the same routine, the same values.
  RoutineLearning same;
  same.routine.length = 6;
  same.routine.tau = 0.2;
  same.episodes = 400;
  same.seed = 1;
  const StepReward reward = [](PostureKey, PostureKey to) {
    return to == 4 ? 1.0 : (to == 3 ? 0.5 : (to == 5 ? 0.3 : 0.1));
  };
  const std::vector<PostureKey> postures = {1, 2, 3, 4, 5};
  EXPECT_EQ(LearnAndCompose(0, postures, reward, same).postures, plain.postures);

  const LearnedRoutine varied = AlternatingCase(kDefaultRepeatCost);
  const RoutineVariety after = MeasureVariety(varied.postures);
  EXPECT_GE(after.distinct, 4);
  EXPECT_LT(after.repeats, before.repeats);
  // Deterministic by seed, and Sarsa still decides: the best posture is danced.
  EXPECT_EQ(AlternatingCase(kDefaultRepeatCost).postures, varied.postures);
  EXPECT_NE(std::find(varied.postures.begin(), varied.postures.end(), 4), varied.postures.end());
}

TEST(RoutineVariety, CountsDistinctPosturesRepeatsAndTheSpreadOfMoves) {
  const std::vector<PostureKey> routine = {7, 8, 7, 8, 9};
  const RoutineVariety v = MeasureVariety(routine, [](PostureKey a, PostureKey b) {
    return static_cast<double>(std::abs(a - b));  // moves of 1, 1, 1, 1
  });
  EXPECT_EQ(v.postures, 5);
  EXPECT_EQ(v.distinct, 3);
  EXPECT_EQ(v.repeats, 2);
  EXPECT_DOUBLE_EQ(v.move_mean, 1.0);
  EXPECT_DOUBLE_EQ(v.move_spread, 0.0);
  const RoutineVariety w = MeasureVariety(
      std::vector<PostureKey>{0, 2, 3},
      [](PostureKey a, PostureKey b) { return static_cast<double>(std::abs(a - b)); });
  EXPECT_DOUBLE_EQ(w.move_mean, 1.5);
  EXPECT_DOUBLE_EQ(w.move_spread, 0.5);
  EXPECT_EQ(MeasureVariety({}).distinct, 0);
}

TEST(Softmax, RepeatCostOnlyTouchesRecentPostures) {
  // Q prefers 2 from 1 and 1 from 2; with the window of the last 2 postures, 1 -> 2 -> ? must
  // leave both 1 and 2 for 3 while 3 is not recent.
  SarsaTable table({0.5, 0.9});
  for (int i = 0; i < 50; ++i)
    LearnRoutine(&table, std::vector<PostureKey>{1, 2, 1}, std::vector<double>{1.0, 1.0});
  RoutineSettings settings;
  settings.length = 3;
  settings.tau = 0.01;
  settings.repeat_cost = 10.0;
  settings.repeat_window = 2;
  session::Random random(4);
  EXPECT_EQ(ComposeRoutine(table, 1, std::vector<PostureKey>{1, 2, 3}, settings, &random),
            (std::vector<PostureKey>{1, 2, 3}));
  settings.repeat_window = 1;  // only the current posture, which may not follow itself anyway
  EXPECT_EQ(ComposeRoutine(table, 1, std::vector<PostureKey>{1, 2, 3}, settings, &random),
            (std::vector<PostureKey>{1, 2, 1}));
}

}  // namespace
}  // namespace odori::learn
