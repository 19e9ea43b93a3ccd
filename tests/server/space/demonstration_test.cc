#include "server/space/demonstration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using testing::Bundled;
using testing::BundledCase;
using ::testing::HasSubstr;

Result<Demonstration> Motion(const std::string& text) {
  return ParseWebotsMotion(text, "dance.motion", BundledCase().robot.model);
}
Result<Demonstration> Json(const std::string& text) {
  return ParseDemonstrationJson(text, "dance.json", BundledCase().robot.model,
                                BundledCase().definition);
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
  auto d = LoadDemonstration(testing::DataPath("demos/tibetan_tap/tap_phrase_a.json"),
                             b.robot.model, b.definition);
  ASSERT_TRUE(d.ok()) << d.error().ToString();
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
  const char* field;    // the message must name this
  const char* problem;  // and say this
};

TEST(DemonstrationTest, BadMotionFilesAreRejectedNamingTheField) {
  const std::string header = "#WEBOTS_MOTION,V1.0,HeadYaw,HeadPitch\n";
  const std::vector<BadInput> cases = {
      {"outside limits", header + "00:00:000,Pose1,0.1,0.9\n", "dance.motion:2 (Pose1), HeadPitch",
       "outside the joint limits"},
      {"unknown joint", "#WEBOTS_MOTION,V1.0,HeadYaw,Tail\n00:00:000,P,0,0\n", "column 4 (Tail)",
       "unknown joint"},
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
    auto d = Motion(c.text);
    ASSERT_FALSE(d.ok()) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.field)) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.problem)) << c.label;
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
      {"unknown joint", doc(R"(["HeadYaw","Tail"])", "[]"), "joints[1]", "unknown joint 'Tail'"},
      {"duplicate", doc(R"(["HeadYaw","HeadYaw"])", "[]"), "joints[1]", "appears twice"},
      {"count", doc(two, R"([{"name":"P","time":0,"values":[0]}])"), "poses[0] (P), values",
       "1 values for 2 joints"},
      {"limits", doc(two, R"([{"name":"P","time":0,"values":[3.0,0]}])"), "poses[0] (P), HeadYaw",
       "outside"},
      {"degrees", doc(two, R"([{"name":"P","time":0,"values":[0,40]}])", "deg"), "HeadPitch",
       "outside"},
      {"string value", doc(two, R"([{"name":"P","time":0,"values":["x",0]}])"), "HeadYaw",
       "number or null"},
      {"no time", doc(two, R"([{"name":"P","values":[0,0]}])"), "poses[0] (P), time", "seconds"},
      {"times",
       doc(two, R"([{"name":"A","time":1,"values":[0,0]},{"name":"B","time":1,"values":[0,0]}])"),
       "poses[1] (B), time", "increase"},
      {"empty", doc(two, "[]"), "dance.json", "no poses"},
  };
  for (const BadInput& c : cases) {
    auto d = Json(c.text);
    ASSERT_FALSE(d.ok()) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.field)) << c.label;
    EXPECT_THAT(d.error().ToString(), HasSubstr(c.problem)) << c.label;
  }
}

TEST(DemonstrationTest, UnknownExtensionIsAnError) {
  const Bundled& b = BundledCase();
  auto d = LoadDemonstration("dance.bvh", b.robot.model, b.definition);
  ASSERT_FALSE(d.ok());
}

}  // namespace
}  // namespace odori::space
