#include "server/space/demonstration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "server/space/demonstration_limits.h"
#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using testing::Bundled;
using testing::BundledCase;
using ::testing::HasSubstr;

ReadOptions Strict() {
  ReadOptions o;
  o.strict = true;
  return o;
}
Result<Demonstration> Motion(const std::string& text, const ReadOptions& options = {}) {
  return ParseWebotsMotion(text, "dance.motion", BundledCase().robot.model,
                           BundledCase().definition, options);
}
Result<Demonstration> Json(const std::string& text, const ReadOptions& options = {}) {
  return ParseDemonstrationJson(text, "dance.json", BundledCase().robot.model,
                                BundledCase().definition, options);
}
const JointDomain& DomainOf(const std::string& joint) {
  return BundledCase().definition.joints[*BundledCase().definition.FindJoint(joint)];
}

TEST(DemonstrationTest, ReadsWebotsMotionWithUndefinedValuesAndPhalanges) {
  auto d = Motion(
      "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch,LPhalanx1,LPhalanx2\n"
      "00:00:000,Pose1,0.1,-0.2,0.4,0.6\n"
      "00:01:250,Pose2,*,0.1,*,*\n"
      "01:02:003,Pose3,0.3,0.0,1,1\n");
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  EXPECT_EQ(d->format, "webots-motion");
  EXPECT_EQ(d->name, "dance");
  EXPECT_EQ(d->joints, (std::vector<std::string>{"HeadYaw", "HeadPitch", "LHand"}));
  ASSERT_EQ(d->poses.size(), 3u);
  EXPECT_DOUBLE_EQ(d->poses[0].values[2], 0.5);  // mean of the phalanges
  EXPECT_FALSE(d->poses[1].defined[0]);
  EXPECT_TRUE(d->poses[1].defined[1]);
  EXPECT_DOUBLE_EQ(d->poses[1].time, 1.25);
  EXPECT_DOUBLE_EQ(d->poses[2].time, 62.003);
  EXPECT_EQ(d->poses[2].line, 4);
}

TEST(DemonstrationTest, MotionTimesRoundTrip) {
  double s = 0;
  ASSERT_TRUE(ParseMotionTime("00:03:000", &s));
  EXPECT_EQ(s, 3.0);
  ASSERT_TRUE(ParseMotionTime("250", &s));
  EXPECT_EQ(s, 0.25);
  ASSERT_TRUE(ParseMotionTime("01:500", &s));
  EXPECT_EQ(s, 1.5);
  EXPECT_FALSE(ParseMotionTime("1:x:000", &s));
  EXPECT_FALSE(ParseMotionTime("", &s));
  EXPECT_EQ(FormatMotionTime(62.003), "01:02:003");
}

TEST(DemonstrationTest, ReadsTheBundledJsonInDegrees) {
  const Bundled& b = BundledCase();
  auto read = LoadDemonstrations(testing::DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                                 b.robot.model, b.definition);
  ASSERT_TRUE(read.ok()) << read.error().ToString();
  ASSERT_EQ(read->size(), 1u);
  const Demonstration* d = &read->front();
  EXPECT_TRUE(d->adjustments.empty());
  EXPECT_EQ(d->name, "tap-phrase-a");
  EXPECT_EQ(d->joints.size(), 26u);
  EXPECT_EQ(d->poses.size(), 4u);
  // 90 degrees of LShoulderPitch in the file is pi/2 at the robot; 30 percent of LHand is 0.3.
  EXPECT_NEAR(d->poses[0].values[2], 1.5707963, 1e-7);
  EXPECT_NEAR(d->poses[0].values[7], 0.3, 1e-12);
}

struct BadInput {
  const char* label;
  std::string text;
  const char* field;         // the message must name this
  const char* problem;       // and say this
  bool strict_only = false;  // refused only when read strictly; clamped or skipped otherwise
};

TEST(DemonstrationTest, BadMotionFilesAreRejectedNamingTheField) {
  const std::string header = "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch\n";
  const std::vector<BadInput> cases = {
      {"outside limits", header + "00:00:000,Pose1,0.1,0.9\n", "dance.motion:2 (Pose1), HeadPitch",
       "0.9 is outside the joint limits [-0.671952, 0.514872]", true},
      {"unknown joint", "#WEBOTS_MOTION,V1.0,HeadYaw,Tail\n00:00:000,P,0,0\n", "column 4 (Tail)",
       "unknown joint 'Tail'", true},
      {"only unknown joints", "#WEBOTS_MOTION,V1.0,Tail\n00:00:000,P,0\n", "dance.motion:1",
       "no joint of robot"},
      {"wrong count", header + "00:00:000,Pose1,0.1\n", "dance.motion:2 (Pose1)",
       "1 values for 2 joints"},
      {"nan", header + "00:00:000,Pose1,nan,0\n", "HeadYaw", "not a finite number"},
      {"text value", header + "00:00:000,Pose1,abc,0\n", "HeadYaw", "not a number"},
      {"duplicate joint", "#WEBOTS_MOTION,V1.0,HeadYaw,HeadYaw\n00:00:000,P,0,0\n",
       "column 4 (HeadYaw)", "appears twice"},
      {"hand twice", "#WEBOTS_MOTION,V1.0,LHand,LPhalanx1\n00:00:000,P,0,0\n", "LPhalanx1",
       "both drive LHand"},
      {"bad time", header + "0:x:0,Pose1,0,0\n", "time", "not [[MM:]SS:]mmm"},
      {"time backwards", header + "00:01:000,A,0,0\n00:00:500,B,0,0\n", "dance.motion:3 (B), time",
       "increase"},
      {"no header", "HeadYaw,HeadPitch\n", "dance.motion:1", "header"},
      {"version", "#WEBOTS_MOTION,V2.0,HeadYaw\n", "dance.motion:1", "version"},
      {"no poses", header, "dance.motion", "no poses"},
  };
  for (const BadInput& c : cases) {
    if (c.label == std::string("only unknown joints")) {
      auto d = Motion(c.text);
      ASSERT_FALSE(d.ok());
      EXPECT_THAT(d.error().ToString(), HasSubstr(c.problem));
      continue;
    }
    auto d = Motion(c.text, Strict());
    ASSERT_FALSE(d.ok()) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.field)) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.problem)) << c.label;
    // Read as users read by default, only limits and unknown joints pass.
    EXPECT_EQ(Motion(c.text).ok(), c.strict_only) << c.label;
  }
}

TEST(DemonstrationTest, BadJsonFilesAreRejectedNamingTheField) {
  auto doc = [](const std::string& joints, const std::string& poses,
                const std::string& units = "rad") {
    return R"({"format":"odori-demonstration","version":1,"name":"d","units":")" + units +
           R"(","joints":)" + joints + R"(,"poses":)" + poses + "}";
  };
  const std::string two = R"(["HeadYaw","HeadPitch"])";
  const std::vector<BadInput> cases = {
      {"syntax", "{", "dance.json", "not valid JSON"},
      {"format", R"({"format":"other"})", "format", "odori-demonstration"},
      // Fields of another type than expected (found by fuzzing: they once threw).
      {"format array", R"({"format":["odori-demonstration"]})", "format", "odori-demonstration"},
      {"version string", R"({"format":"odori-demonstration","version":"1"})", "version", "1"},
      {"units number",
       R"({"format":"odori-demonstration","version":1,"name":"d","units":7,"joints":[],"poses":[]})",
       "units", "must be a string"},
      {"pose name number", doc(two, R"([{"name":3,"time":0,"values":[0,0]}])"), "poses[0].name",
       "must be a string"},
      {"units", doc(two, "[]", "grad"), "units", "rad"},
      {"unknown joint", doc(R"(["HeadYaw","Tail"])", R"([{"name":"P","time":0,"values":[0,0]}])"),
       "joints[1]", "unknown joint 'Tail'", true},
      {"duplicate", doc(R"(["HeadYaw","HeadYaw"])", "[]"), "joints[1]", "appears twice"},
      {"count", doc(two, R"([{"name":"P","time":0,"values":[0]}])"), "poses[0] (P), values",
       "1 values for 2 joints"},
      {"limits", doc(two, R"([{"name":"P","time":0,"values":[3.0,0]}])"), "poses[0] (P), HeadYaw",
       "outside", true},
      {"degrees", doc(two, R"([{"name":"P","time":0,"values":[0,40]}])", "deg"), "HeadPitch",
       "outside", true},
      {"string value", doc(two, R"([{"name":"P","time":0,"values":["x",0]}])"), "HeadYaw",
       "number or null"},
      {"no time", doc(two, R"([{"name":"P","values":[0,0]}])"), "poses[0] (P), time", "seconds"},
      {"times",
       doc(two, R"([{"name":"A","time":1,"values":[0,0]},{"name":"B","time":1,"values":[0,0]}])"),
       "poses[1] (B), time", "increase"},
      {"empty", doc(two, "[]"), "dance.json", "no poses"},
  };
  for (const BadInput& c : cases) {
    auto d = Json(c.text, Strict());
    ASSERT_FALSE(d.ok()) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.field)) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.problem)) << c.label;
    EXPECT_EQ(Json(c.text).ok(), c.strict_only) << c.label;
  }
}

TEST(DemonstrationTest, UnknownExtensionIsAnError) {
  const Bundled& b = BundledCase();
  testing::TempDir dir;
  std::ofstream(dir / "dance.bvh") << "HIERARCHY\n";
  auto d = LoadDemonstrations(dir / "dance.bvh", b.robot.model, b.definition);
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.error().ToString(), HasSubstr("unknown demonstration format '.bvh'"));
}

// TaiChi.motion's ElbowRoll 0 where NAO's range stops 2 degrees short of it, StandUpFromFront's
// HipPitch -1.6 rad past -1.53589: clamped onto the space's domain and reported per joint.
TEST(DemonstrationTest, MotionValuesPastTheLimitsAreClampedAndReportedPerJoint) {
  auto d = Motion(
      "#WEBOTS_MOTION,V1.0,LElbowRoll,RHipPitch,HeadYaw\n"
      "00:00:000,A,0,-1.6,0.1\n"
      "00:01:000,B,-0.5,-1.0,0.2\n"
      "00:02:000,C,0.01,-1.7,0.3\n");
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  const JointDomain& elbow = DomainOf("LElbowRoll");
  const JointDomain& hip = DomainOf("RHipPitch");
  ASSERT_EQ(d->adjustments.clamped.size(), 2u);
  const JointClamp& e = d->adjustments.clamped[0];
  EXPECT_EQ(e.joint, "LElbowRoll");
  EXPECT_EQ(e.unit, Unit::kDegree);
  EXPECT_EQ(e.clamped, 2);
  EXPECT_EQ(e.values, 3);
  // 0.01 rad is 0.573 degrees, past the domain's upper bound (about -2.01 degrees).
  EXPECT_NEAR(e.largest_excess, 0.01 * 180 / M_PI - elbow.upper, 1e-9);
  const JointClamp& h = d->adjustments.clamped[1];
  EXPECT_EQ(h.joint, "RHipPitch");
  EXPECT_EQ(h.clamped, 2);
  EXPECT_NEAR(h.largest_excess, hip.lower - (-1.7 * 180 / M_PI), 1e-9);
  // Moved onto the bounds, the rest untouched.
  EXPECT_NEAR(FromRobot(Unit::kDegree, d->poses[0].values[0]), elbow.upper, 1e-9);
  EXPECT_DOUBLE_EQ(d->poses[1].values[0], -0.5);
  EXPECT_NEAR(FromRobot(Unit::kDegree, d->poses[2].values[1]), hip.lower, 1e-9);
  EXPECT_DOUBLE_EQ(d->poses[1].values[1], -1.0);
  EXPECT_EQ(DescribeClamp(e).substr(0, 40), "LElbowRoll: 2 of 3 values clamped, by up");
}

// Hands in percent: the JSON format's degree units read LHand as percent of opening.
TEST(DemonstrationTest, JsonHandsClampInPercent) {
  auto d = Json(R"({"format":"odori-demonstration","version":1,"name":"d","units":"deg",
                    "joints":["LHand","HeadYaw"],
                    "poses":[{"name":"A","time":0,"values":[120,10]},
                             {"name":"B","time":1,"values":[-5,null]}]})");
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  ASSERT_EQ(d->adjustments.clamped.size(), 1u);
  const JointClamp& c = d->adjustments.clamped[0];
  EXPECT_EQ(c.joint, "LHand");
  EXPECT_EQ(c.unit, Unit::kPercent);
  EXPECT_EQ(c.clamped, 2);
  EXPECT_NEAR(c.largest_excess, 20.0, 1e-9);
  EXPECT_NEAR(d->poses[0].values[0], 1.0, 1e-12);
  EXPECT_NEAR(d->poses[1].values[0], 0.0, 1e-12);
  EXPECT_THAT(DescribeClamp(c), HasSubstr("by up to 20 percent"));
}

// A value on the robot's limit lies a hair outside the domain, which is rounded inward to 0.01
// degrees (SideStepLeft.motion's LAnkleRoll -0.397761): it is on the bound, not clamped.
TEST(DemonstrationTest, AValueOnTheRobotLimitIsNotReportedAsClamped) {
  const JointDomain& ankle = DomainOf("LAnkleRoll");
  ASSERT_GT(ankle.lower, -0.397761 * 180 / M_PI);  // the rounding this guards against
  for (const ReadOptions& options : {ReadOptions{}, Strict()}) {
    auto d = Motion("#WEBOTS_MOTION,V1.0,LAnkleRoll\n00:00:000,A,-0.397761\n", options);
    ASSERT_TRUE(d.ok()) << d.error().ToString();
    EXPECT_TRUE(d->adjustments.clamped.empty());
  }
}

// Pepper's HipPitch, HipRoll and KneePitch, and finger joints, are skipped and named.
TEST(DemonstrationTest, JointsTheRobotLacksAreSkippedAndNamed) {
  auto d = Motion(
      "#WEBOTS_MOTION,V1.0,HipPitch,HeadYaw,KneePitch,LFinger11\n"
      "00:00:000,A,0.3,0.1,zz,0.2\n");
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  EXPECT_EQ(d->joints, std::vector<std::string>{"HeadYaw"});
  EXPECT_DOUBLE_EQ(d->poses[0].values[0], 0.1);
  EXPECT_EQ(d->adjustments.skipped_joints,
            (std::vector<std::string>{"HipPitch", "KneePitch", "LFinger11"}));
  auto j = Json(R"({"format":"odori-demonstration","version":1,"name":"d","units":"rad",
                    "joints":["HipRoll","HeadPitch"],
                    "poses":[{"name":"A","time":0,"values":[0.5,-0.1]}]})");
  ASSERT_TRUE(j.ok()) << j.error().ToString();
  EXPECT_EQ(j->joints, std::vector<std::string>{"HeadPitch"});
  EXPECT_EQ(j->adjustments.skipped_joints, std::vector<std::string>{"HipRoll"});
  EXPECT_DOUBLE_EQ(j->poses[0].values[0], -0.1);
}

}  // namespace
}  // namespace odori::space
