#include "clients/bots/simulated_evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "clients/cli/ws_transport.h"

namespace odori::bots {
namespace {

TEST(SimulatedEvaluatorTest, ScoresStayInTheRangeAndRepeatBySeed) {
  auto a = SimulatedPanel(3, 11, {}, 0.1);
  auto b = SimulatedPanel(3, 11, {}, 0.1);
  for (std::int64_t e = 0; e < 200; ++e) {
    const std::vector<std::int64_t> posture{e, 1000 + e, 4};
    for (std::size_t k = 0; k < a.size(); ++k) {
      const int x = a[k].Score(0, 1, 10, posture);
      EXPECT_EQ(x, b[k].Score(0, 1, 10, posture));
      EXPECT_GE(x, 1);
      EXPECT_LE(x, 10);
    }
  }
}

TEST(SimulatedEvaluatorTest, ANoiselessAgreeingPanelScoresTheSharedTaste) {
  EvaluatorProfile exact;
  exact.agreement = 1.0;
  exact.noise = 0.0;
  auto panel = SimulatedPanel(2, 5, exact, 0.0);
  for (std::int64_t e = 0; e < 50; ++e) {
    const std::vector<std::int64_t> posture{e, 7};
    EXPECT_EQ(panel[0].Score(1, 1, 10, posture), panel[1].Score(1, 1, 10, posture));
  }
}

TEST(SimulatedEvaluatorTest, BiasShiftsTheMeanAndFatigueWidensTheNoise) {
  EvaluatorProfile p;
  p.noise = 0.1;
  p.fatigue = 0.0;
  auto panel = SimulatedPanel(2, 3, p, 0.2);  // biases -0.2 and +0.2
  double low = 0, high = 0;
  for (std::int64_t e = 0; e < 400; ++e) {
    low += panel[0].Score(0, 1, 100, {e});
    high += panel[1].Score(0, 1, 100, {e});
  }
  EXPECT_GT((high - low) / 400.0, 25.0);  // about 0.4 of the range apart

  // The same posture again and again: the spread of its scores grows with fatigue.
  auto spread = [](double fatigue) {
    EvaluatorProfile q;
    q.noise = 0.05;
    q.fatigue = fatigue;
    SimulatedEvaluator s(Taste(1), q, 9);
    std::vector<double> late;
    for (int i = 0; i < 2000; ++i) {
      const int x = s.Score(0, 0, 100, {42});
      if (i >= 1000) late.push_back(x);
    }
    const double mean = std::accumulate(late.begin(), late.end(), 0.0) / late.size();
    double v = 0;
    for (double x : late) v += (x - mean) * (x - mean);
    return std::sqrt(v / late.size());
  };
  EXPECT_GT(spread(0.002), 1.5 * spread(0.0));
}

TEST(SimulatedEvaluatorTest, GivenCoordinatesTheTasteIsSmoothInTheJointValues) {
  // One limb of 101 elements along a line: element k at k / 100 on both joints.
  auto coordinates = std::make_shared<ElementCoordinates>();
  coordinates->limbs.emplace_back();
  for (std::int64_t k = 0; k <= 100; ++k) {
    coordinates->limbs[0].push_back(k);
    coordinates->at[k] = {k / 100.0, k / 100.0};
  }
  const Taste taste = PanelTaste(3, coordinates);
  // Its ideal element scores (almost) 1; the liking falls away smoothly on either side.
  std::int64_t ideal = 0;
  for (std::int64_t k = 0; k <= 100; ++k)
    if (taste.Liking(0, 0, k) > taste.Liking(0, 0, ideal)) ideal = k;
  EXPECT_GT(taste.Liking(0, 0, ideal), 0.999);
  for (std::int64_t k = 1; k <= 100; ++k) {
    const double step = std::abs(taste.Liking(0, 0, k) - taste.Liking(0, 0, k - 1));
    EXPECT_LT(step, 0.1) << "neighbours score alike";
    if (k <= ideal) {
      EXPECT_GE(taste.Liking(0, 0, k), taste.Liking(0, 0, k - 1));
    } else {
      EXPECT_LE(taste.Liking(0, 0, k), taste.Liking(0, 0, k - 1));
    }
  }
  // The same seed, the same taste; criteria like different things; unknown ids fall back.
  EXPECT_EQ(PanelTaste(3, coordinates).Liking(1, 0, 40), taste.Liking(1, 0, 40));
  double differs = 0;
  for (std::int64_t k = 0; k <= 100; ++k)
    differs += std::abs(taste.Liking(0, 0, k) - taste.Liking(1, 0, k));
  EXPECT_GT(differs, 1.0);
  EXPECT_GE(taste.Liking(0, 0, 5000), 0.0);
  EXPECT_LT(taste.Liking(0, 0, 5000), 1.0);

  // The liking grades the whole limb: the cube of the share of its elements lying at least as
  // far, so that the median element scores about 1/8 and the scale is used from end to end.
  std::vector<double> likings;
  for (std::int64_t k = 0; k <= 100; ++k) likings.push_back(taste.Liking(0, 0, k));
  std::sort(likings.begin(), likings.end());
  EXPECT_NEAR(likings[50], 0.125, 0.02);
  EXPECT_LT(likings.front(), 0.01);
}

TEST(SimulatedEvaluatorTest, RetentionLikesTheLearnedElementsAndInnovationAnImaginedIdeal) {
  // Element k at k / 100; elements 10 and 90 were learned from a dancer.
  auto coordinates = std::make_shared<ElementCoordinates>();
  coordinates->limbs.emplace_back();
  for (std::int64_t k = 0; k <= 100; ++k) {
    coordinates->limbs[0].push_back(k);
    coordinates->at[k] = {k / 100.0};
  }
  coordinates->learned = {10, 90};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Taste taste = PanelTaste(seed, coordinates);
    // Retention is highest on the learned elements and falls with the distance to the nearer.
    EXPECT_GT(taste.Liking(0, 0, 10), taste.Liking(0, 0, 20));
    EXPECT_GT(taste.Liking(0, 0, 90), taste.Liking(0, 0, 80));
    EXPECT_GT(taste.Liking(0, 0, 20), taste.Liking(0, 0, 50));
    EXPECT_GT(taste.Liking(0, 0, 10), 0.999);
    EXPECT_EQ(taste.Liking(0, 0, 10), taste.Liking(0, 0, 90));
    // Innovation likes an element no dancer showed.
    std::int64_t ideal = 0;
    for (std::int64_t k = 0; k <= 100; ++k)
      if (taste.Liking(1, 0, k) > taste.Liking(1, 0, ideal)) ideal = k;
    EXPECT_NE(ideal, 10);
    EXPECT_NE(ideal, 90);
  }
}

TEST(WsUrlTest, ParsesHostPortAndPath) {
  auto a = client::ParseWsUrl("ws://127.0.0.1:8080/ws");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, "8080");
  EXPECT_EQ(a->path, "/ws");
  auto b = client::ParseWsUrl("ws://example.org");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->port, "80");
  EXPECT_EQ(b->path, "/ws");
  EXPECT_FALSE(client::ParseWsUrl("http://x:1/ws").ok());
  EXPECT_FALSE(client::ParseWsUrl("ws://x:port/ws").ok());
  EXPECT_NE(client::ParseWsUrl("wss://x/ws").error().message.find("wss"), std::string::npos);
}

}  // namespace
}  // namespace odori::bots
