#include "server/space/choregraphe_behavior.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "tests/server/space/test_space.h"
#include "tests/server/space/xar_writer.h"

namespace odori::space {
namespace {

using testing::BundledCase;
using ::testing::HasSubstr;
using testing::XarBehavior;
using testing::XarCurves;
using testing::XarCurveSpec;
using testing::XarFlowBox;
using testing::XarLink;
using testing::XarTimelineBox;

constexpr double kDeg = std::numbers::pi / 180.0;

Result<std::vector<Demonstration>> Read(const std::string& xar, const ReadOptions& options = {}) {
  return ReadChoregrapheBehavior(xar, "dance/behavior.xar", "dance", BundledCase().robot.model,
                                 BundledCase().definition, options);
}

ReadOptions Strict() {
  ReadOptions o;
  o.strict = true;
  return o;
}

int Column(const Demonstration& d, const std::string& joint) {
  for (std::size_t c = 0; c < d.joints.size(); ++c)
    if (d.joints[c] == joint) return static_cast<int>(c);
  return -1;
}

// One Timeline box started by the root, with the given curves.
std::string OneTimeline(
    const std::string& curves,
    const std::string& attributes = R"(enable="1" fps="25" start_frame="1" end_frame="-1")",
    const std::string& ns = testing::kOldNamespace) {
  return XarBehavior(
      XarTimelineBox("Dance", 1, curves, attributes) + XarLink(0, 2, 1, 2) + XarLink(1, 4, 0, 4),
      ns);
}

TEST(ChoregrapheBehaviorTest, APoseAtEveryKeyedFrameWithTheOtherCurvesInterpolated) {
  auto read = Read(OneTimeline(XarCurves({{"HeadYaw", {{10, 0.0}, {30, 40.0}}},
                                          {"HeadPitch", {{20, -10.0}}},
                                          {"LHand", {{10, 0.25}, {30, 0.75}}, 1}})));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ASSERT_EQ(read->size(), 1u);
  const Demonstration& d = read->front();
  EXPECT_EQ(d.name, "dance/Dance");
  EXPECT_EQ(d.format, "choregraphe");
  EXPECT_EQ(d.joints, (std::vector<std::string>{"HeadYaw", "HeadPitch", "LHand"}));
  ASSERT_EQ(d.poses.size(), 3u);
  // Frame / fps, as Choregraphe's own export times keys.
  EXPECT_DOUBLE_EQ(d.poses[0].time, 10.0 / 25);
  EXPECT_DOUBLE_EQ(d.poses[1].time, 20.0 / 25);
  EXPECT_DOUBLE_EQ(d.poses[2].time, 30.0 / 25);
  EXPECT_EQ(d.poses[1].name, "frame 20");
  // HeadYaw halfway between its flat ends at frame 20; HeadPitch held from its only key.
  EXPECT_NEAR(d.poses[1].values[0], 20.0 * kDeg, 1e-9);
  EXPECT_NEAR(d.poses[0].values[1], -10.0 * kDeg, 1e-9);
  EXPECT_NEAR(d.poses[2].values[1], -10.0 * kDeg, 1e-9);
  // Hands in unit 1 are the robot's 0..1.
  EXPECT_NEAR(d.poses[1].values[2], 0.5, 1e-9);
  EXPECT_GT(d.poses[1].line, 0);
  EXPECT_TRUE(d.adjustments.empty());
}

TEST(ChoregrapheBehaviorTest, ExplicitTangentsOfEachKind) {
  // Linear into frame 20 and constant after it: HeadYaw rises straight, then holds.
  const std::string keys = R"(<Key frame="10" value="0">
  <Tangent side="left" interpType="linear" abscissaParam="0" ordinateParam="0" />
  <Tangent side="right" interpType="linear" abscissaParam="3" ordinateParam="1" />
</Key>
<Key frame="20" value="30">
  <Tangent side="left" interpType="linear" abscissaParam="-3" ordinateParam="0" />
  <Tangent side="right" interpType="constant" abscissaParam="3" ordinateParam="0" />
</Key>
<Key frame="40" value="-10">
  <Tangent side="left" interpType="bezier" abscissaParam="-5" ordinateParam="0" />
  <Tangent side="right" interpType="bezier" abscissaParam="5" ordinateParam="0" />
</Key>
)";
  auto read = Read(OneTimeline(
      XarCurves({{"HeadYaw", {}, 0, false, keys}, {"HeadPitch", {{15, 5.0}, {30, 6.0}}}})));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const Demonstration& d = read->front();
  ASSERT_EQ(d.poses.size(), 5u);                         // frames 10, 15, 20, 30, 40
  EXPECT_NEAR(d.poses[1].values[0], 15.0 * kDeg, 1e-9);  // straight line at frame 15
  EXPECT_NEAR(d.poses[3].values[0], 30.0 * kDeg, 1e-9);  // held at frame 30
  EXPECT_NEAR(d.poses[4].values[0], -10.0 * kDeg, 1e-9);
}

TEST(ChoregrapheBehaviorTest, MutedCurvesAndKeysPastTheEndFrameAreNotRead) {
  auto read = Read(OneTimeline(XarCurves({{"HeadYaw", {{10, 5.0}, {50, 6.0}, {90, 7.0}}},
                                          {"HeadPitch", {{30, 1.0}}, 0, true},
                                          {"LShoulderPitch", {{70, 20.0}}}}),
                               R"(enable="1" fps="25" start_frame="1" end_frame="60")"));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const Demonstration& d = read->front();
  EXPECT_EQ(d.joints, std::vector<std::string>{"HeadYaw"});
  ASSERT_EQ(d.poses.size(), 2u);  // frames 10 and 50; 90 is past end_frame
  EXPECT_DOUBLE_EQ(d.poses[1].time, 2.0);
  EXPECT_THAT(d.adjustments.notes,
              ::testing::Contains(HasSubstr("1 key(s) past end_frame 60 do not play")));
  EXPECT_THAT(d.adjustments.notes,
              ::testing::Contains(HasSubstr("LShoulderPitch: every key lies outside the frames the "
                                            "timeline plays (start_frame 1, end_frame 60)")));
}

TEST(ChoregrapheBehaviorTest, UndefinedUnitReadsHandsAsFractionsAndTheRestAsDegrees) {
  auto read = Read(OneTimeline(XarCurves(
      {{"LHand", {{5, 0.5}}, -1}, {"HeadYaw", {{5, 30.0}}, -1}, {"RHand", {{5, 0.7}}, 1}})));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const Demonstration& d = read->front();
  EXPECT_NEAR(d.poses[0].values[Column(d, "LHand")], 0.5, 1e-12);
  EXPECT_NEAR(d.poses[0].values[Column(d, "HeadYaw")], 30.0 * kDeg, 1e-12);
  EXPECT_NEAR(d.poses[0].values[Column(d, "RHand")], 0.7, 1e-12);
}

TEST(ChoregrapheBehaviorTest, BothNamespacesReadAlike) {
  const std::string curves = XarCurves({{"HeadYaw", {{5, 10.0}, {25, -10.0}}}});
  auto older = Read(OneTimeline(curves, R"(enable="1" fps="25")", testing::kOldNamespace));
  auto newer = Read(OneTimeline(curves, R"(enable="1" fps="25")", testing::kNewNamespace));
  ASSERT_TRUE(older.ok()) << older.error().ToString();
  ASSERT_TRUE(newer.ok()) << newer.error().ToString();
  ASSERT_EQ(older->front().poses.size(), newer->front().poses.size());
  EXPECT_EQ(older->front().poses[1].values, newer->front().poses[1].values);
}

// root -> "Go to pose" -> "Dance" -> "Bow"; "Spare" is never linked. The file lists them in
// another order: the links decide.
TEST(ChoregrapheBehaviorTest, TimelinesComeInTheOrderTheLinksPlayThemUnlinkedOnesLast) {
  const std::string head = XarCurves({{"HeadYaw", {{5, 10.0}}}});
  const std::string diagram = XarTimelineBox("Spare", 4, head) + XarTimelineBox("Bow", 3, head) +
                              XarTimelineBox("Dance", 2, head) +
                              XarTimelineBox("Go to pose", 1, head) + XarFlowBox("Play Sound", 5) +
                              XarLink(2, 4, 3, 2) + XarLink(0, 2, 1, 2) + XarLink(0, 2, 5, 2) +
                              XarLink(1, 4, 2, 2) + XarLink(3, 4, 0, 4) + XarLink(4, 4, 0, 4);
  auto read = Read(XarBehavior(diagram));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ASSERT_EQ(read->size(), 4u);
  EXPECT_EQ((*read)[0].name, "dance/Go to pose");
  EXPECT_EQ((*read)[1].name, "dance/Dance");
  EXPECT_EQ((*read)[2].name, "dance/Bow");
  EXPECT_EQ((*read)[3].name, "dance/Spare");
  for (int i = 0; i < 3; ++i) EXPECT_TRUE((*read)[i].adjustments.notes.empty()) << i;
  EXPECT_THAT((*read)[3].adjustments.notes,
              ::testing::ElementsAre(HasSubstr("Choregraphe never plays it")));
  // Each timeline is its own demonstration, with content of its own.
  EXPECT_NE((*read)[0].content_hash, (*read)[1].content_hash);
}

// A Timeline box whose BehaviorLayer keyframe holds a nested motion box, and a flow box whose
// diagram holds another: both read, after their parents, named by their box path.
TEST(ChoregrapheBehaviorTest, NestedBoxesAreReadUnderTheirBoxPath) {
  const std::string arms =
      XarTimelineBox("Arms", 1, XarCurves({{"LShoulderPitch", {{3, 40.0}, {9, 50.0}}}}));
  const std::string dance = XarTimelineBox(
      "Dance", 1, XarCurves({{"HeadYaw", {{5, 10.0}, {45, 0.0}}}}),
      R"(enable="1" fps="25" start_frame="1" end_frame="-1")", arms + XarLink(0, 2, 1, 2));
  const std::string group = XarFlowBox(
      "Group", 2,
      XarTimelineBox("Kick", 7, XarCurves({{"LKneePitch", {{4, 30.0}}}})) + XarLink(0, 2, 7, 2));
  auto read = Read(XarBehavior(dance + group + XarLink(0, 2, 1, 2) + XarLink(1, 4, 2, 2)));
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ASSERT_EQ(read->size(), 3u);
  EXPECT_EQ((*read)[0].name, "dance/Dance");
  EXPECT_EQ((*read)[1].name, "dance/Dance/Arms");
  EXPECT_EQ((*read)[2].name, "dance/Group/Kick");
  for (const Demonstration& d : *read) EXPECT_TRUE(d.adjustments.notes.empty()) << d.name;
}

TEST(ChoregrapheBehaviorTest, ADisabledTimelineCarriesNoMotion) {
  const std::string off =
      XarTimelineBox("Off", 1, XarCurves({{"HeadYaw", {{5, 10.0}}}}), R"(enable="0" fps="25")");
  auto read = Read(XarBehavior(off + XarLink(0, 2, 1, 2)));
  ASSERT_FALSE(read.ok());
  EXPECT_THAT(read.error().ToString(), HasSubstr("dance/behavior.xar: the behavior has no motion"));
}

// Pepper's HipPitch, HipRoll and KneePitch: skipped and named; refused when read strictly.
TEST(ChoregrapheBehaviorTest, PepperJointsAreSkippedUnlessReadStrictly) {
  const std::string xar = OneTimeline(XarCurves({{"HipPitch", {{30, -0.39}}},
                                                 {"HeadYaw", {{30, 0.4}}},
                                                 {"HipRoll", {{30, -0.4}}},
                                                 {"KneePitch", {{30, -0.15}}}}));
  auto read = Read(xar);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  EXPECT_EQ(read->front().joints, std::vector<std::string>{"HeadYaw"});
  EXPECT_EQ(read->front().adjustments.skipped_joints,
            (std::vector<std::string>{"HipPitch", "HipRoll", "KneePitch"}));
  auto strict = Read(xar, Strict());
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(strict.error().ToString(), HasSubstr("(box 'Dance'), ActuatorCurve HipPitch"));
  EXPECT_THAT(strict.error().ToString(), HasSubstr("unknown joint 'HipPitch'"));
  // A timeline of Pepper's joints only has no motion for NAO.
  auto pepper = Read(OneTimeline(XarCurves({{"HipPitch", {{30, -0.39}}}})));
  ASSERT_FALSE(pepper.ok());
  EXPECT_THAT(pepper.error().ToString(), HasSubstr("drive only HipPitch"));
}

// Real dances exceed NAO's limits (ElbowRoll 0 and 95 degrees, HeadPitch 41): clamped and
// reported, or refused when read strictly.
TEST(ChoregrapheBehaviorTest, ValuesPastTheLimitsAreClampedAndReported) {
  const std::string xar = OneTimeline(XarCurves(
      {{"LElbowRoll", {{10, 0.0}, {20, -95.0}, {30, -40.0}}}, {"HeadPitch", {{20, 41.0}}}}));
  auto read = Read(xar);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  const DemonstrationAdjustments& a = read->front().adjustments;
  ASSERT_EQ(a.clamped.size(), 2u);
  const JointDomain& elbow =
      BundledCase().definition.joints[*BundledCase().definition.FindJoint("LElbowRoll")];
  EXPECT_EQ(a.clamped[0].joint, "LElbowRoll");
  EXPECT_EQ(a.clamped[0].clamped, 2);
  EXPECT_EQ(a.clamped[0].values, 3);
  EXPECT_NEAR(a.clamped[0].largest_excess, elbow.lower + 95.0, 1e-6);
  EXPECT_EQ(a.clamped[1].joint, "HeadPitch");
  EXPECT_EQ(a.clamped[1].clamped, 3);  // held at 41 on every pose
  auto strict = Read(xar, Strict());
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(strict.error().ToString(), HasSubstr("dance/behavior.xar:"));
  EXPECT_THAT(strict.error().ToString(), HasSubstr("(box 'Dance') frame 10, LElbowRoll: 0 is "
                                                   "outside the joint limits"));
}

struct BadBehavior {
  const char* label;
  std::string xar;
  const char* where;
  const char* problem;
};

TEST(ChoregrapheBehaviorTest, BadBehaviorsAreRefusedNamingFileLineAndBox) {
  const std::string out_of_order = R"(<Key frame="30" value="1" />
<Key frame="20" value="2" />
)";
  const std::vector<BadBehavior> cases = {
      {"not xml", "<ChoregrapheProject><Box name=\"root\">", "dance/behavior.xar:1",
       "not well-formed XML"},
      {"other root", "<?xml version=\"1.0\"?>\n<Package name=\"x\" />", "dance/behavior.xar:2",
       "expected a ChoregrapheProject element"},
      {"no root box", "<ChoregrapheProject xar_version=\"3\" />", "dance/behavior.xar:1",
       "no root Box"},
      {"no motion", XarBehavior(XarFlowBox("Say", 1)), "dance/behavior.xar",
       "the behavior has no motion timeline"},
      {"keys out of order", OneTimeline(XarCurves({{"HeadYaw", {}, 0, false, out_of_order}})),
       "(box 'Dance'), Key of HeadYaw", "keys out of order: frame 20 after frame 30"},
      {"duplicate frame", OneTimeline(XarCurves({{"HeadYaw", {{10, 1.0}, {10, 2.0}}}})),
       "Key of HeadYaw", "keys out of order: frame 10 after frame 10"},
      {"value",
       OneTimeline(XarCurves({{"HeadYaw", {}, 0, false, "<Key frame=\"3\" value=\"x\" />"}})),
       "(box 'Dance'), Key value", "'x' is not a number"},
      {"nan",
       OneTimeline(XarCurves({{"HeadYaw", {}, 0, false, "<Key frame=\"3\" value=\"nan\" />"}})),
       "Key of HeadYaw", "not a finite number"},
      {"frame",
       OneTimeline(XarCurves({{"HeadYaw", {}, 0, false, "<Key frame=\"2.5\" value=\"1\" />"}})),
       "Key frame", "'2.5' is not an integer"},
      {"fps", OneTimeline(XarCurves({{"HeadYaw", {{3, 1.0}}}}), R"(enable="1" fps="0")"),
       "(box 'Dance'), Timeline fps", "must be a positive number"},
      {"unit", OneTimeline(XarCurves({{"HeadYaw", {{3, 1.0}}, 7}})), "ActuatorCurve HeadYaw unit",
       "7 is not 0 (degrees)"},
      {"interpolation",
       OneTimeline(XarCurves({{"HeadYaw",
                               {},
                               0,
                               false,
                               "<Key frame=\"3\" value=\"1\"><Tangent side=\"left\" "
                               "interpType=\"spline\" abscissaParam=\"-1\" ordinateParam=\"0\" "
                               "/></Key>"}})),
       "(box 'Dance'), Tangent", "interpType 'spline' is not bezier, linear or constant"},
      {"two curves", OneTimeline(XarCurves({{"HeadYaw", {{3, 1.0}}}, {"HeadYaw", {{5, 1.0}}}})),
       "ActuatorCurve HeadYaw", "a second curve for the joint"},
  };
  for (const BadBehavior& c : cases) {
    auto read = Read(c.xar);
    ASSERT_FALSE(read.ok()) << c.label;
    EXPECT_THAT(read.error().ToString(), HasSubstr(c.where)) << c.label;
    EXPECT_THAT(read.error().ToString(), HasSubstr(c.problem)) << c.label;
  }
}

TEST(ChoregrapheBehaviorTest, AProjectFolderListsItsBehaviors) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "party/behavior_1");
  std::filesystem::create_directories(dir / "party/greeting");
  std::ofstream(dir / "party/party.pml") << testing::PmlProjectFile(
      "Party", {{"behavior_1", "behavior.xar"}, {"greeting", "behavior.xar"}});
  std::ofstream(dir / "party/behavior_1/behavior.xar")
      << OneTimeline(XarCurves({{"HeadYaw", {{5, 10.0}, {15, 0.0}}}}));
  std::ofstream(dir / "party/greeting/behavior.xar") << XarBehavior(XarFlowBox("Say", 1));
  const auto& b = BundledCase();
  for (const auto& path : {dir / "party", dir / "party/party.pml"}) {
    auto read = LoadDemonstrations(path, b.robot.model, b.definition);
    ASSERT_TRUE(read.ok()) << read.error().ToString();
    ASSERT_EQ(read->size(), 1u);  // the greeting has no motion
    EXPECT_EQ(read->front().name, "Party/behavior_1/Dance");
    EXPECT_EQ(read->front().source, (dir / "party/behavior_1/behavior.xar").string());
  }
  // The behavior read alone is labelled by its folder; its content is the same demonstration.
  auto alone =
      LoadDemonstrations(dir / "party/behavior_1/behavior.xar", b.robot.model, b.definition);
  ASSERT_TRUE(alone.ok()) << alone.error().ToString();
  EXPECT_EQ(alone->front().name, "behavior_1/Dance");
  auto project = LoadDemonstrations(dir / "party", b.robot.model, b.definition);
  EXPECT_EQ(alone->front().content_hash, project->front().content_hash);

  // A listed behavior that is missing fails the whole project.
  std::ofstream(dir / "party/party.pml") << testing::PmlProjectFile(
      "Party", {{"behavior_1", "behavior.xar"}, {"gone", "behavior.xar"}});
  auto missing = LoadDemonstrations(dir / "party", b.robot.model, b.definition);
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error().ToString(), HasSubstr("party.pml:"));
  EXPECT_THAT(missing.error().ToString(), HasSubstr("cannot open Choregraphe behavior"));
  // A folder without a project file.
  auto none = LoadDemonstrations(dir / "party/greeting", b.robot.model, b.definition);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error().ToString(), HasSubstr("holds no Choregraphe project"));
}

TEST(ChoregrapheBehaviorTest, LearningATimelineMakesARoutine) {
  const auto& b = BundledCase();
  testing::TempDir dir;
  std::ofstream(dir / "dance.xar")
      << OneTimeline(XarCurves({{"HeadYaw", {{10, 0.0}, {40, 30.0}, {70, -30.0}}},
                                {"HeadPitch", {{10, 0.0}}},
                                {"LShoulderPitch", {{10, 80.0}, {70, 20.0}}},
                                {"RShoulderPitch", {{10, 80.0}}},
                                {"LShoulderRoll", {{10, 10.0}}},
                                {"RShoulderRoll", {{10, -10.0}}},
                                {"LElbowYaw", {{10, -70.0}}},
                                {"RElbowYaw", {{10, 70.0}}},
                                {"LElbowRoll", {{10, -30.0}}},
                                {"RElbowRoll", {{10, 30.0}}},
                                {"LWristYaw", {{10, 0.0}}},
                                {"RWristYaw", {{10, 0.0}}},
                                {"LHand", {{10, 0.3}}, 1},
                                {"RHand", {{10, 0.3}}, 1},
                                {"LHipYawPitch", {{10, 0.0}}},
                                {"LHipRoll", {{10, 0.0}}},
                                {"LHipPitch", {{10, -25.0}}},
                                {"LKneePitch", {{10, 40.0}}},
                                {"LAnklePitch", {{10, -20.0}}},
                                {"LAnkleRoll", {{10, 0.0}}},
                                {"RHipRoll", {{10, 0.0}}},
                                {"RHipPitch", {{10, -25.0}}},
                                {"RKneePitch", {{10, 40.0}}},
                                {"RAnklePitch", {{10, -20.0}}},
                                {"RAnkleRoll", {{10, 0.0}}},
                                {"RHipYawPitch", {{10, 0.0}}}}));
  DanceSpace s(b.definition);
  auto learned = LearnFiles(&s, b.robot.model, {dir / "dance.xar"});
  ASSERT_TRUE(learned.ok()) << learned.error().ToString();
  ASSERT_EQ(learned->size(), 1u);
  const Routine* r = s.FindRoutine("dance/Dance");
  ASSERT_NE(r, nullptr);
  ASSERT_EQ(r->steps.size(), 3u);
  EXPECT_DOUBLE_EQ(r->steps[2].time, 70.0 / 25);
  EXPECT_EQ(s.demonstrations()[0].format, "choregraphe");
}

}  // namespace
}  // namespace odori::space
