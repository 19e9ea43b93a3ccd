#include "server/space/learning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using testing::Bundled;
using testing::BundledCase;
using ::testing::HasSubstr;

TEST(LearningTest, BundledSetGivesFiveSevenFiveElements) {
  DanceSpace s = testing::LearnedBundledSpace();
  EXPECT_EQ(s.elements(0).size(), 5u);  // L1 head
  EXPECT_EQ(s.elements(1).size(), 7u);  // L2 upper body
  EXPECT_EQ(s.elements(2).size(), 5u);  // L3 lower body
  EXPECT_EQ(s.postures().size(), 7u);
  ASSERT_EQ(s.routines().size(), 2u);
  EXPECT_EQ(s.routines()[0].steps.size(), 4u);
  // Every learned element remembers its demonstration and pose.
  const ElementTable& head = s.elements(0);
  for (std::size_t r = 0; r < head.size(); ++r) {
    EXPECT_EQ(head.origin(r), Origin::kLearned);
    EXPECT_GT(head.source(r), 0);
    EXPECT_GE(head.pose(r), 0);
  }
}

TEST(LearningTest, RelearningTheSameFileAddsNothing) {
  const Bundled& b = BundledCase();
  DanceSpace s = testing::LearnedBundledSpace();
  auto demo = LoadDemonstration(testing::DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                                b.robot.model, b.definition);
  ASSERT_TRUE(demo.ok());
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->already_learned);
  EXPECT_EQ(s.elements(1).size(), 7u);
}

TEST(LearningTest, PartialPosesGiveElementsOnlyForCoveredLimbs) {
  const Bundled& b = BundledCase();
  DanceSpace s(b.definition);
  auto demo = ParseWebotsMotion(
      "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch,LShoulderPitch\n"
      "00:00:000,A,0.1,0.1,0.5\n00:01:000,B,0.3,0.1,*\n",
      "head.motion", b.robot.model);
  ASSERT_TRUE(demo.ok()) << demo.error().ToString();
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->new_elements[0], 2);
  EXPECT_EQ(r->new_elements[1], 0);
  EXPECT_EQ(r->postures, 0);  // no pose covers every limb
  EXPECT_FALSE(r->routine);
}

TEST(LearningTest, MimicJointFollowsItsMasterWithAWarning) {
  const Bundled& b = BundledCase();
  DanceSpace s(b.definition);
  std::string header = "#WEBOTS_MOTION,V1.0";
  std::string row = "00:00:000,P";
  for (const char* j :
       {"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
        "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"}) {
    header += std::string(",") + j;
    row += std::string(",") + (std::string(j) == "LHipYawPitch"   ? "-0.1"
                               : std::string(j) == "RHipYawPitch" ? "-0.2"
                                                                  : "0");
  }
  auto demo = ParseWebotsMotion(header + "\n" + row + "\n", "legs.motion", b.robot.model);
  ASSERT_TRUE(demo.ok()) << demo.error().ToString();
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_THAT(r->warnings[0], HasSubstr("RHipYawPitch"));
  const auto legs = s.elements(2).values(0);
  EXPECT_DOUBLE_EQ(legs[0], legs[6]);  // RHipYawPitch == LHipYawPitch, in degrees
}

TEST(LearningTest, ValueOutsideANarrowedDomainChangesNothing) {
  const Bundled& b = BundledCase();
  SpaceDefinition def = b.definition;
  def.joints[*def.FindJoint("HeadYaw")].upper = 10.0;  // narrower than the robot allows
  DanceSpace s(def);
  auto demo = ParseWebotsMotion(
      "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch\n00:00:000,A,0.0,0.0\n"
      "00:01:000,B,0.5,0.0\n",
      "head.motion", b.robot.model);
  ASSERT_TRUE(demo.ok());
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(), HasSubstr("pose 'B', HeadYaw"));
  EXPECT_TRUE(s.elements(0).empty());
  EXPECT_TRUE(s.demonstrations().empty());
}

TEST(LearningTest, LearnFilesIsAllOrNothing) {
  const Bundled& b = BundledCase();
  SpaceDefinition def = b.definition;
  def.joints[*def.FindJoint("HeadYaw")].upper = 25.0;  // phrase b turns the head to 30 degrees
  DanceSpace s(def);
  auto learned = LearnFiles(&s, b.robot.model,
                            {testing::DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                             testing::DataPath("demos/tibetan_tap/tap_phrase_b.motion")});
  ASSERT_FALSE(learned.ok());
  EXPECT_THAT(learned.error().ToString(), HasSubstr("tap_phrase_b.motion"));
  // The first file's elements were rolled back too.
  for (int l = 0; l < 3; ++l) EXPECT_TRUE(s.elements(l).empty());
  EXPECT_TRUE(s.postures().empty());
  EXPECT_TRUE(s.routines().empty());
  EXPECT_TRUE(s.demonstrations().empty());
  EXPECT_EQ(s.next_id(), 1);
}

}  // namespace
}  // namespace odori::space
