#include "server/space/dance_space.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using ::testing::HasSubstr;
using testing::SmallDefinition;

TEST(DanceSpaceTest, SameIsStrictlyBelowTwiceTheNeighborhood) {
  const std::vector<double> a = {10.0, -4.0};
  // Eq. 3 with d = 1: exactly 2 apart is a different element, a hair closer is the same one.
  EXPECT_FALSE(Same(a, std::vector<double>{12.0, -4.0}, 1.0));
  EXPECT_TRUE(Same(a, std::vector<double>{11.999999, -4.0}, 1.0));
  EXPECT_TRUE(Same(a, a, 1.0));
  // Distance over both joints: (3, 4) is exactly 2 d = 5 away for d = 2.5.
  EXPECT_FALSE(Same(a, std::vector<double>{13.0, 0.0}, 2.5));
  EXPECT_TRUE(Same(a, std::vector<double>{13.0, -0.01}, 2.5));
  EXPECT_DOUBLE_EQ(Psi(a, std::vector<double>{13.0, 0.0}), 5.0);
}

TEST(DanceSpaceTest, MaxNeighborhoodUsesTheNarrowestDomain) {
  // Eq. 1: floor((upper - lower + 1) / 2) of the narrowest domain, here [0, 10].
  SpaceDefinition def = SmallDefinition({{-100, 100}, {0, 10}}, 1);
  EXPECT_EQ(MaxNeighborhood(def, def.limbs[0]), 5.0);
  def = SmallDefinition({{0, 9}}, 1);
  EXPECT_EQ(MaxNeighborhood(def, def.limbs[0]), 5.0);
}

TEST(DanceSpaceTest, DefinitionErrorsNameTheField) {
  struct Case {
    SpaceDefinition def;
    const char* expected;
  };
  std::vector<Case> cases;
  cases.push_back({SmallDefinition({{0, 10}}, 6), "neighborhood"});
  cases.push_back({SmallDefinition({{0, 10}}, 1.5), "integer"});
  cases.push_back({SmallDefinition({{0, 10}}, 0), "neighborhood"});
  cases.push_back({SmallDefinition({{10, 0}}, 1), "lower < upper"});
  cases.push_back({SmallDefinition({{0, 10}}, 1, 0), "capacity"});
  SpaceDefinition two = SmallDefinition({{0, 10}, {0, 10}}, 1);
  two.limbs.push_back(Limb{"L2", "", {1}, Constraint::kFree, 1, 10});
  cases.push_back({two, "already in limb"});
  SpaceDefinition dup = SmallDefinition({{0, 10}, {0, 10}}, 1);
  dup.joints[1].name = dup.joints[0].name;
  cases.push_back({dup, "unique"});
  SpaceDefinition orphan = SmallDefinition({{0, 10}, {0, 10}}, 1);
  orphan.limbs[0].joints = {0};
  cases.push_back({orphan, "no limb"});
  for (const Case& c : cases) {
    auto r = ValidateDefinition(c.def);
    ASSERT_FALSE(r.ok()) << c.expected;
    EXPECT_THAT(r.error().ToString(), HasSubstr(c.expected));
  }
  EXPECT_TRUE(ValidateDefinition(SmallDefinition({{0, 10}}, 5)).ok());
}

TEST(DanceSpaceTest, BundledConfigIsThePapersInstantiation) {
  const SpaceDefinition& def = testing::BundledCase().definition;
  ASSERT_EQ(def.limbs.size(), 3u);
  EXPECT_EQ(def.joints.size(), 26u);
  EXPECT_EQ(def.limbs[0].joints.size(), 2u);
  EXPECT_EQ(def.limbs[1].joints.size(), 12u);
  EXPECT_EQ(def.limbs[2].joints.size(), 12u);
  EXPECT_EQ(def.limbs[0].constraint, Constraint::kFree);
  EXPECT_EQ(def.limbs[1].constraint, Constraint::kFree);
  EXPECT_EQ(def.limbs[2].constraint, Constraint::kConstrained);
  // Domains are the robot limits in degrees (hands in percent), rounded inward.
  const JointDomain& pitch = def.joints[*def.FindJoint("HeadPitch")];
  EXPECT_EQ(pitch.lower, -38.5);
  EXPECT_EQ(pitch.upper, 29.49);
  const JointDomain& hand = def.joints[*def.FindJoint("LHand")];
  EXPECT_EQ(hand.unit, Unit::kPercent);
  EXPECT_EQ(hand.upper, 100.0);
}

TEST(DanceSpaceTest, UnitsConvertInOnePlace) {
  EXPECT_DOUBLE_EQ(ToRobot(Unit::kDegree, 180.0), 3.141592653589793);
  EXPECT_DOUBLE_EQ(FromRobot(Unit::kDegree, 3.141592653589793), 180.0);
  EXPECT_DOUBLE_EQ(ToRobot(Unit::kPercent, 40.0), 0.4);
  EXPECT_DOUBLE_EQ(FromRobot(Unit::kPercent, 0.4), 40.0);
}

TEST(ElementTableTest, StoresProvenanceAndFindsIds) {
  ElementTable t(2);
  t.AppendLearned(3, std::vector<double>{1, 2}, 1, 4);
  const JointChange change{1, 6.0};
  t.AppendImagined(7, std::vector<double>{1, 8}, 3, std::span(&change, 1));
  EXPECT_EQ(t.FindRow(7), 1);
  EXPECT_EQ(t.FindRow(5), -1);
  EXPECT_EQ(t.FirstRowAfter(3), 1u);
  EXPECT_EQ(t.FirstRowAfter(7), 2u);
  DanceElement e = t.Get(1);
  EXPECT_EQ(e.origin, Origin::kImagined);
  EXPECT_EQ(e.parent, 3);
  ASSERT_EQ(e.changes.size(), 1u);
  EXPECT_EQ(e.changes[0], change);
  EXPECT_EQ(t.Get(0).pose, 4);
  EXPECT_TRUE(t.changes(0).empty());
}

}  // namespace
}  // namespace odori::space
