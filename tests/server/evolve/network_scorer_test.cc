#include "server/evolve/network_scorer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "server/evolve/posture_features.h"
#include "server/session/random.h"
#include "server/space/imagination.h"
#include "tests/server/space/test_space.h"

namespace odori::evolve {
namespace {

// Random postures of the bundled space: one element per limb.
std::vector<session::Genome> Postures(const space::DanceSpace& s, int count, std::uint64_t seed) {
  session::Random random(seed);
  std::vector<session::Genome> out;
  for (int i = 0; i < count; ++i) {
    session::Genome g;
    for (std::size_t l = 0; l < s.limbs().size(); ++l) {
      const space::ElementTable& t = s.elements(static_cast<int>(l));
      g.push_back(t.id(random.Below(t.size())));
    }
    out.push_back(std::move(g));
  }
  return out;
}

TEST(NetworkScorer, LearnsScoresThatFollowThePostureAndKnowsWhatItDoesNotKnow) {
  space::DanceSpace s = space::testing::LearnedBundledSpace();
  space::Imagine(&s, &space::testing::BundledCase().robot.couplings, {});
  const robot::RobotModel& model = space::testing::BundledCase().robot.model;
  auto features = FeatureExtractor::Create(s, model);
  ASSERT_TRUE(features.ok());
  // A panel that likes symmetric postures near the learned ones: a smooth function of what
  // the scorer sees.
  auto panel = [&](const session::Genome& g) {
    const PostureFeatures f = *features->Of(g);
    return std::vector<double>{1.0 + 9.0 * f.symmetry, 10.0 - 9.0 * std::min(1.0, f.novelty)};
  };
  const auto train = Postures(s, 120, 1), test = Postures(s, 40, 2);
  std::vector<std::vector<double>> targets;
  for (const auto& g : train) targets.push_back(panel(g));

  auto scorer = MakeNetworkScorer(s, model, 2, 7);
  ASSERT_TRUE(scorer.ok()) << scorer.error().ToString();
  EXPECT_FALSE((*scorer)->Estimate(train[0])) << "nothing learned yet";
  (*scorer)->Learn(train, targets);
  double squared = 0.0, baseline = 0.0;
  double mean[2] = {0, 0};
  for (const auto& t : targets) mean[0] += t[0] / targets.size(), mean[1] += t[1] / targets.size();
  for (const auto& g : test) {
    const auto e = (*scorer)->Estimate(g);
    ASSERT_TRUE(e);
    const auto truth = panel(g);
    for (int c = 0; c < 2; ++c) {
      squared += std::pow(e->mean[c] - truth[c], 2) / 80.0;
      baseline += std::pow(mean[c] - truth[c], 2) / 80.0;
      EXPECT_GE(e->spread[c], 0.0);
    }
  }
  EXPECT_LT(std::sqrt(squared), 0.5 * std::sqrt(baseline))
      << "on unseen postures it does far better than the panel's mean";

  // Deterministic by seed.
  auto again = MakeNetworkScorer(s, model, 2, 7);
  (*again)->Learn(train, targets);
  EXPECT_EQ((*again)->Estimate(test[3])->mean, (*scorer)->Estimate(test[3])->mean);
}

TEST(NetworkScorer, SavedAsJsonItIsRestoredPredictingExactlyTheSame) {
  space::DanceSpace s = space::testing::LearnedBundledSpace();
  const robot::RobotModel& model = space::testing::BundledCase().robot.model;
  auto scorer = MakeNetworkScorer(s, model, 2, 11, 3);
  ASSERT_TRUE(scorer.ok()) << scorer.error().ToString();
  EXPECT_EQ((*scorer)->ToJson(), "") << "nothing learned, nothing to save";
  const auto train = Postures(s, 30, 4), test = Postures(s, 10, 5);
  std::vector<std::vector<double>> targets;
  for (std::size_t i = 0; i < train.size(); ++i)
    targets.push_back({1.0 + static_cast<double>(i % 10), 10.0 - static_cast<double>(i % 7)});
  (*scorer)->Learn(train, targets);
  const std::string saved = (*scorer)->ToJson();
  ASSERT_FALSE(saved.empty());
  auto restored = RestoreNetworkScorer(s, model, saved);
  ASSERT_TRUE(restored.ok()) << restored.error().ToString();
  for (const auto& g : test) {
    const auto a = (*scorer)->Estimate(g), b = (*restored)->Estimate(g);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->mean, b->mean);
    EXPECT_EQ(a->spread, b->spread);
  }
  EXPECT_EQ((*restored)->ToJson(), saved);

  // What does not fit is named.
  EXPECT_FALSE(RestoreNetworkScorer(s, model, "{}").ok());
  EXPECT_FALSE(RestoreNetworkScorer(s, model, "not json").ok());
  std::string other = saved;
  const std::string two = "\"criteria\": 2";
  ASSERT_NE(other.find(two), std::string::npos);
  other.replace(other.find(two), two.size(), "\"criteria\": 3");
  auto wrong = RestoreNetworkScorer(s, model, other);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("not the 3 criteria"), std::string::npos)
      << wrong.error().message;
}

}  // namespace
}  // namespace odori::evolve
