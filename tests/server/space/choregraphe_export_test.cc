#include "server/space/choregraphe_export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "server/space/choregraphe_behavior.h"
#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using ::testing::HasSubstr;

// Writes the project's files under `dir`.
void WriteProject(const std::vector<ProjectFile>& files, const testing::TempDir& dir) {
  std::filesystem::create_directories(dir / "out/behavior_1");
  for (const ProjectFile& f : files) std::ofstream(dir / ("out/" + f.path)) << f.text;
}

TEST(ChoregrapheExportTest, TheProjectListsItsBehaviorAndLinksTheTimeline) {
  DanceSpace s = testing::LearnedBundledSpace();
  auto files = ExportChoregrapheProject(s, s.routines()[0]);
  ASSERT_TRUE(files.ok()) << files.error().ToString();
  ASSERT_EQ(files->size(), 3u);
  EXPECT_EQ((*files)[0].path, "tap-phrase-a.pml");
  EXPECT_THAT((*files)[0].text,
              HasSubstr("<BehaviorDescription name=\"behavior\" src=\"behavior_1\" "
                        "xar=\"behavior.xar\" />"));
  EXPECT_EQ((*files)[1].path, "manifest.xml");
  EXPECT_THAT((*files)[1].text, HasSubstr("<package uuid=\"odori-tap-phrase-a\""));
  EXPECT_THAT((*files)[1].text, HasSubstr("<behaviorContent path=\"behavior_1\">"));
  EXPECT_EQ((*files)[2].path, "behavior_1/behavior.xar");
  const std::string& xar = (*files)[2].text;
  EXPECT_THAT(xar, HasSubstr("<Timeline enable=\"1\" fps=\"25\" start_frame=\"1\""));
  EXPECT_THAT(xar, HasSubstr("actuator=\"LHand\" recordable=\"0\" mute=\"0\" unit=\"1\""));
  EXPECT_THAT(xar, HasSubstr("actuator=\"HeadYaw\" recordable=\"0\" mute=\"0\" unit=\"0\""));
  // root onStart -> the timeline's onStart, its onStopped -> root onStopped.
  EXPECT_THAT(xar, HasSubstr("<Link inputowner=\"1\" indexofinput=\"2\" outputowner=\"0\" "
                             "indexofoutput=\"2\" />"));
  EXPECT_THAT(xar, HasSubstr("<Link inputowner=\"0\" indexofinput=\"4\" outputowner=\"1\" "
                             "indexofoutput=\"4\" />"));
}

// Export, import: the same poses within the format's precision (six significant digits of
// degrees, times on the 25 fps grid), played from the root as Choregraphe would.
TEST(ChoregrapheExportTest, ExportedProjectsReadBackToTheSameKeyposes) {
  const testing::Bundled& b = testing::BundledCase();
  DanceSpace s = testing::LearnedBundledSpace();
  for (const Routine& routine : s.routines()) {
    auto files = ExportChoregrapheProject(s, routine);
    ASSERT_TRUE(files.ok()) << files.error().ToString();
    testing::TempDir dir;
    WriteProject(*files, dir);
    auto back = LoadDemonstrations(dir / "out", b.robot.model, b.definition);
    ASSERT_TRUE(back.ok()) << back.error().ToString();
    ASSERT_EQ(back->size(), 1u);
    const Demonstration& d = back->front();
    EXPECT_EQ(d.name, ChoregrapheProjectName(routine.name) + "/behavior_1/" + routine.name);
    EXPECT_TRUE(d.adjustments.empty()) << routine.name;
    ASSERT_EQ(d.poses.size(), routine.steps.size());
    ASSERT_EQ(d.joints.size(), s.joints().size());
    for (std::size_t p = 0; p < routine.steps.size(); ++p) {
      EXPECT_NEAR(d.poses[p].time, 1.0 + routine.steps[p].time, 0.5 / kChoregrapheFps + 1e-9);
      const std::vector<double> expected =
          s.PostureRobotValues(*s.FindPosture(routine.steps[p].posture));
      for (std::size_t j = 0; j < s.joints().size(); ++j) {
        const JointDomain& k = s.joints()[j];
        EXPECT_EQ(d.joints[j], k.name);
        EXPECT_NEAR(FromRobot(k.unit, d.poses[p].values[j]), FromRobot(k.unit, expected[j]),
                    k.unit == Unit::kDegree ? 1e-3 : 1e-4)
            << routine.name << " step " << p << " " << k.name;
      }
    }
  }
}

TEST(ChoregrapheExportTest, StepsCloserThanAFrameGetFramesOfTheirOwn) {
  DanceSpace s = testing::LearnedBundledSpace();
  Routine r = s.routines()[0];
  r.steps[1].time = r.steps[0].time + 0.01;
  auto files = ExportChoregrapheProject(s, r, ExportOptions{0.0});
  ASSERT_TRUE(files.ok());
  const std::string& xar = (*files)[2].text;
  EXPECT_THAT(xar, HasSubstr("<Key frame=\"1\" "));  // time 0 goes to the first frame
  EXPECT_THAT(xar, HasSubstr("<Key frame=\"2\" "));  // and the next step one frame later
}

TEST(ChoregrapheExportTest, NamesBecomeFileNamesAndEscapedXml) {
  EXPECT_EQ(ChoregrapheProjectName("my dance/part 1"), "my_dance_part_1");
  EXPECT_EQ(ChoregrapheProjectName(".hidden"), "_.hidden");
  DanceSpace s = testing::LearnedBundledSpace();
  Routine r = s.routines()[0];
  r.name = "a <b> & \"c\"";
  auto files = ExportChoregrapheProject(s, r);
  ASSERT_TRUE(files.ok());
  EXPECT_THAT((*files)[2].text, HasSubstr("<Box name=\"a &lt;b&gt; &amp; &quot;c&quot;\""));
  Routine empty{99, "empty", {}, 0};
  EXPECT_FALSE(ExportChoregrapheProject(s, empty).ok());
}

}  // namespace
}  // namespace odori::space
