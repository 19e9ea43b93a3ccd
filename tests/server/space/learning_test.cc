#include "server/space/learning.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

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
  auto demo = LoadDemonstrations(testing::DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                                 b.robot.model, b.definition);
  ASSERT_TRUE(demo.ok());
  auto r = Learn(&s, b.robot.model, demo->front());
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
      "head.motion", b.robot.model, b.definition);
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
  auto demo =
      ParseWebotsMotion(header + "\n" + row + "\n", "legs.motion", b.robot.model, b.definition);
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
  // Read strictly, as `odori space learn --strict` does: the domain is Learn's to refuse.
  ReadOptions strict;
  strict.strict = true;
  const std::string text =
      "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch\n00:00:000,A,0.0,0.0\n"
      "00:01:000,B,0.5,0.0\n";
  auto demo = ParseWebotsMotion(text, "head.motion", b.robot.model, def, strict);
  ASSERT_TRUE(demo.ok());
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(),
              HasSubstr("pose 'B', HeadYaw: 28.6479 deg is outside the space's domain"));
  EXPECT_TRUE(s.elements(0).empty());
  EXPECT_TRUE(s.demonstrations().empty());
  // Read by default, the value is clamped onto the narrowed domain, and reported.
  auto clamped = ParseWebotsMotion(text, "head.motion", b.robot.model, def);
  ASSERT_TRUE(clamped.ok()) << clamped.error().ToString();
  ASSERT_EQ(clamped->adjustments.clamped.size(), 1u);
  EXPECT_NEAR(clamped->adjustments.clamped[0].largest_excess, 0.5 * 180 / M_PI - 10.0, 1e-9);
  ASSERT_TRUE(Learn(&s, b.robot.model, *clamped).ok());
  EXPECT_DOUBLE_EQ(s.elements(0).values(1)[0], 10.0);
  ASSERT_EQ(s.demonstrations().size(), 1u);
  EXPECT_EQ(s.demonstrations()[0].adjustments, clamped->adjustments);
}

// The cause of SideStepLeft.motion's refusal: LoadSpaceConfig rounds the robot's limits inward
// to 0.01 degrees, so LAnkleRoll's -0.397761 rad (-22.79005 degrees, the robot's own limit) lay
// outside the domain [-22.79, ...] that Learn checked to 1e-6. On the bound, it is learned.
TEST(LearningTest, AValueOnTheRobotLimitIsOnTheInwardRoundedDomainBound) {
  const Bundled& b = BundledCase();
  const JointDomain& ankle = b.definition.joints[*b.definition.FindJoint("LAnkleRoll")];
  const robot::Joint& joint = b.robot.model.joints()[*b.robot.model.FindJoint("LAnkleRoll")];
  const double limit = FromRobot(Unit::kDegree, joint.lower);
  ASSERT_GT(ankle.lower - limit, 1e-6);  // rounded inward by more than the old tolerance
  ASSERT_LT(ankle.lower - limit, 0.01);
  ReadOptions strict;
  strict.strict = true;
  std::string header = "#WEBOTS_MOTION,V1.0", row = "00:00:000,P";
  for (const char* j :
       {"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
        "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"}) {
    header += std::string(",") + j;
    row += std::string(j) == "LAnkleRoll" ? ",-0.397761" : ",0";
  }
  auto demo = ParseWebotsMotion(header + "\n" + row + "\n", "step.motion", b.robot.model,
                                b.definition, strict);
  ASSERT_TRUE(demo.ok()) << demo.error().ToString();
  DanceSpace s(b.definition);
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_EQ(r->new_elements[2], 1);
  EXPECT_EQ(s.elements(2).values(0)[5], ankle.lower);  // stored on the bound itself
  EXPECT_TRUE(s.demonstrations()[0].adjustments.empty());
}

TEST(LearningTest, LearnFilesIsAllOrNothing) {
  const Bundled& b = BundledCase();
  SpaceDefinition def = b.definition;
  def.joints[*def.FindJoint("HeadYaw")].upper = 25.0;  // phrase b turns the head to 30 degrees
  DanceSpace s(def);
  ReadOptions strict;
  strict.strict = true;
  auto learned = LearnFiles(&s, b.robot.model,
                            {testing::DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                             testing::DataPath("demos/tibetan_tap/tap_phrase_b.motion")},
                            strict);
  ASSERT_FALSE(learned.ok());
  EXPECT_THAT(learned.error().ToString(), HasSubstr("tap_phrase_b.motion"));
  // The first file's elements were rolled back too.
  for (int l = 0; l < 3; ++l) EXPECT_TRUE(s.elements(l).empty());
  EXPECT_TRUE(s.postures().empty());
  EXPECT_TRUE(s.routines().empty());
  EXPECT_TRUE(s.demonstrations().empty());
  EXPECT_EQ(s.next_id(), 1);
}

// A long demonstration wandering back over its own poses: each posture takes, on every limb, the
// lowest-id learned element Same as its pose (what a scan in id order finds first).
TEST(LearningTest, ALongDemonstrationReusesTheFirstSameElement) {
  const Bundled& b = BundledCase();
  DanceSpace s = testing::LearnedBundledSpace();
  std::string header = "#WEBOTS_MOTION,V1.0", rows;
  for (const JointDomain& k : b.definition.joints) header += "," + k.name;
  std::uint32_t seed = 7;
  auto next = [&seed] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
  for (int p = 0; p < 600; ++p) {
    rows += FormatMotionTime(p * 0.04) + ",P" + std::to_string(p);
    for (const JointDomain& k : b.definition.joints) {
      // Each joint near the middle of its domain, 0, 0.5 or 1 degree off: about half the pairs
      // of poses are Same, so a pose often has several earlier elements to choose from.
      const double v = (k.lower + k.upper) / 2 + 0.5 * static_cast<double>(next() % 3);
      rows += "," + std::to_string(ToRobot(k.unit, v));
    }
    rows += "\n";
  }
  auto demo = ParseWebotsMotion(header + "\n" + rows, "walk.motion", b.robot.model, b.definition);
  ASSERT_TRUE(demo.ok()) << demo.error().ToString();
  auto r = Learn(&s, b.robot.model, *demo);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_LT(r->new_elements[1], 300);  // many poses come back near earlier ones
  std::size_t checked = 0;
  for (const Posture& posture : s.postures()) {
    if (posture.demonstration != s.demonstrations().back().id) continue;
    const std::size_t p = std::stoul(posture.name.substr(posture.name.find("/P") + 2));
    for (std::size_t l = 0; l < s.limbs().size(); ++l) {
      std::vector<double> values;
      for (int k : s.limbs()[l].joints)
        values.push_back(FromRobot(b.definition.joints[k].unit, demo->poses[p].values[k]));
      if (l == 2) values[6] = values[0];  // RHipYawPitch follows LHipYawPitch
      const ElementTable& t = s.elements(static_cast<int>(l));
      ElementId first = 0;
      for (std::size_t row = 0; row < t.size() && !first; ++row)
        if (t.origin(row) == Origin::kLearned &&
            Same(t.values(row), values, s.limbs()[l].neighborhood))
          first = t.id(row);
      EXPECT_EQ(posture.elements[l], first) << "pose " << p << " limb " << l;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 600u * 3);
}

}  // namespace
}  // namespace odori::space
