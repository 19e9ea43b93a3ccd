#include "server/space/imagination.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using testing::AllValues;
using testing::SmallDefinition;
using V = std::vector<std::vector<double>>;

void AddLearned(DanceSpace* s, std::vector<double> v) {
  s->mutable_elements(0).AppendLearned(s->NextId(), v, 0, 0);
}

TEST(ImaginationTest, SingleJointHandCheckableCase) {
  // Domains [0, 10] and [0, 4], d = 1: lattices {0,2,4,6,8,10} and {0,2,4}.
  DanceSpace s(SmallDefinition({{0, 10}, {0, 4}}, 1));
  AddLearned(&s, {0, 0});
  ImaginationReport r = Imagine(&s, nullptr, {});
  ASSERT_EQ(r.limbs.size(), 1u);
  EXPECT_EQ(r.limbs[0].candidates, 6 + 3);
  EXPECT_EQ(r.limbs[0].same, 2);  // (0,0) twice: the parent itself
  EXPECT_EQ(r.limbs[0].kept, 7);
  EXPECT_EQ(AllValues(s, 0), (V{{0, 0}, {2, 0}, {4, 0}, {6, 0}, {8, 0}, {10, 0}, {0, 2}, {0, 4}}));
  // Provenance: parent and the one joint changed, by how much.
  const DanceElement e = s.elements(0).Get(7);
  EXPECT_EQ(e.origin, Origin::kImagined);
  EXPECT_EQ(e.parent, s.elements(0).id(0));
  ASSERT_EQ(e.changes.size(), 1u);
  EXPECT_EQ(e.changes[0], (JointChange{1, 4.0}));
}

TEST(ImaginationTest, NearDuplicatesOfEarlierElementsAreDropped) {
  DanceSpace s(SmallDefinition({{0, 10}, {0, 4}}, 1));
  AddLearned(&s, {0, 0});
  AddLearned(&s, {5, 1});  // off the lattice: (4,1) and (6,1) are 1 from it
  ImaginationReport r = Imagine(&s, nullptr, {});
  // Parent (0,0): (4,0) and (6,0) are 1.41 from (5,1), so Same; (2,0), (8,0), (10,0), (0,2),
  // (0,4) are kept. Parent (5,1): every J1 value is within 1 of a stored element, (5,0) and
  // (5,2) are 1 from the parent, (5,4) is 3 from it: kept.
  EXPECT_EQ(r.limbs[0].candidates, 18);
  EXPECT_EQ(r.limbs[0].kept, 6);
  EXPECT_EQ(AllValues(s, 0), (V{{0, 0}, {5, 1}, {2, 0}, {8, 0}, {10, 0}, {0, 2}, {0, 4}, {5, 4}}));
}

TEST(ImaginationTest, TwoJointVariantChangesPairsTogether) {
  DanceSpace s(SmallDefinition({{0, 10}, {0, 4}}, 1));
  AddLearned(&s, {0, 0});
  ImagineOptions o;
  o.joints_per_change = 2;
  ImaginationReport r = Imagine(&s, nullptr, o);
  EXPECT_EQ(r.limbs[0].candidates, 6 * 3);
  EXPECT_EQ(r.limbs[0].kept, 17);
  EXPECT_EQ(PlannedCandidates(s, 0, 2), 18);
}

TEST(ImaginationTest, KJointVariantHonoursTheCandidateCap) {
  DanceSpace s(SmallDefinition({{0, 10}, {0, 10}, {0, 10}, {0, 10}}, 1));
  AddLearned(&s, {1, 1, 1, 1});
  ImagineOptions o;
  o.joints_per_change = 3;
  EXPECT_EQ(PlannedCandidates(s, 0, 3), 4 * 6 * 6 * 6);
  o.max_candidates = 100;
  ImaginationReport r = Imagine(&s, nullptr, o);
  EXPECT_EQ(r.limbs[0].candidates, 100);
  EXPECT_TRUE(r.limbs[0].candidate_cap_reached);
}

TEST(ImaginationTest, StopsWhenTheLimbIsFull) {
  DanceSpace s(SmallDefinition({{0, 10}, {0, 4}}, 1, /*capacity=*/5));
  AddLearned(&s, {0, 0});
  ImaginationReport r = Imagine(&s, nullptr, {});
  EXPECT_TRUE(r.limbs[0].capacity_reached);
  EXPECT_EQ(s.elements(0).size(), 5u);
}

TEST(ImaginationTest, ConstrainedLimbsNeverImagine) {
  SpaceDefinition def = SmallDefinition({{0, 10}, {0, 4}}, 1);
  def.limbs[0].constraint = Constraint::kConstrained;
  DanceSpace s(def);
  AddLearned(&s, {0, 0});
  ImaginationReport r = Imagine(&s, nullptr, {});
  EXPECT_TRUE(r.limbs[0].constrained);
  EXPECT_EQ(s.elements(0).size(), 1u);
}

TEST(ImaginationTest, CouplingLimitsDropUnreachableCandidates) {
  // J2's range shrinks to [0, 2] degrees once J1 passes 6 degrees.
  constexpr double kDeg = 3.141592653589793 / 180.0;
  robot::CouplingLimits limits({robot::CouplingLimit{
      "J1", "J2", {0.0, 6 * kDeg, 7 * kDeg}, {0.0, 0.0, 0.0}, {4 * kDeg, 4 * kDeg, 2 * kDeg}}});
  DanceSpace s(SmallDefinition({{0, 10}, {0, 4}}, 1));
  AddLearned(&s, {10, 0});
  ImaginationReport r = Imagine(&s, &limits, {});
  // (10, 4) breaks the limit; (10, 2) is allowed.
  EXPECT_EQ(r.limbs[0].coupling_rejected, 1);
  for (const auto& v : AllValues(s, 0)) EXPECT_FALSE(v[0] == 10 && v[1] == 4);
}

TEST(ImaginationTest, IndexAndNaiveScanGiveTheSameElementsInTheSameOrder) {
  const testing::Bundled& b = testing::BundledCase();
  DanceSpace a = testing::LearnedBundledSpace();
  DanceSpace n = a;
  ImagineOptions o;
  const ImaginationReport ra = Imagine(&a, &b.robot.couplings, o);
  o.index = IndexKind::kNaive;
  const ImaginationReport rn = Imagine(&n, &b.robot.couplings, o);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(ra.limbs[l].kept, rn.limbs[l].kept);
    EXPECT_EQ(AllValues(a, l), AllValues(n, l));
  }
  EXPECT_GT(ra.kept(), 1000);
}

TEST(ImaginationTest, BundledCaseCountsAreStable) {
  // Deterministic: these are the figures the demo prints (docs/IMAGINATION.md explains them).
  DanceSpace s = testing::LearnedBundledSpace();
  const ImaginationReport r = Imagine(&s, &testing::BundledCase().robot.couplings, {});
  EXPECT_EQ(r.limbs[0].parents, 5);
  EXPECT_EQ(r.limbs[1].parents, 7);
  EXPECT_EQ(r.limbs[0].candidates, PlannedCandidates(testing::LearnedBundledSpace(), 0, 1));
  EXPECT_EQ(r.limbs[0].kept, 535);
  EXPECT_EQ(r.limbs[1].kept, 6662);
  EXPECT_TRUE(r.limbs[2].constrained);
  // Imagining again finds nothing new.
  EXPECT_EQ(Imagine(&s, &testing::BundledCase().robot.couplings, {}).kept(), 0);
}

}  // namespace
}  // namespace odori::space
