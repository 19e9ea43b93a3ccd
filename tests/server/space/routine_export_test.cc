#include "server/space/routine_export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/server/space/test_space.h"

namespace odori::space {
namespace {

using ::testing::HasSubstr;

TEST(RoutineExportTest, MotionExportReadsBackToTheSameValues) {
  const testing::Bundled& b = testing::BundledCase();
  DanceSpace s = testing::LearnedBundledSpace();
  const Routine& routine = s.routines()[0];
  auto text = ExportWebotsMotion(s, routine);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  EXPECT_THAT(*text, HasSubstr("LPhalanx8"));

  auto back = ParseWebotsMotion(*text, "exported.motion", b.robot.model, b.definition);
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  ASSERT_EQ(back->poses.size(), routine.steps.size());
  ASSERT_EQ(back->joints.size(), s.joints().size());
  for (std::size_t p = 0; p < routine.steps.size(); ++p) {
    EXPECT_NEAR(back->poses[p].time, 1.0 + routine.steps[p].time, 1e-9);  // default lead-in
    const std::vector<double> expected =
        s.PostureRobotValues(*s.FindPosture(routine.steps[p].posture));
    for (std::size_t j = 0; j < s.joints().size(); ++j) {
      EXPECT_EQ(back->joints[j], s.joints()[j].name);
      EXPECT_NEAR(back->poses[p].values[j], expected[j], 1e-6) << s.joints()[j].name;
    }
  }
}

TEST(RoutineExportTest, MotionRoundTripThroughTheSpaceKeepsElements) {
  // Export a learned routine, learn the exported file into a fresh space: same elements.
  const testing::Bundled& b = testing::BundledCase();
  DanceSpace s = testing::LearnedBundledSpace();
  auto text = ExportWebotsMotion(s, s.routines()[1], ExportOptions{0.0});
  ASSERT_TRUE(text.ok());
  auto demo = ParseWebotsMotion(*text, "again.motion", b.robot.model, b.definition);
  ASSERT_TRUE(demo.ok());
  DanceSpace fresh(b.definition);
  ASSERT_TRUE(Learn(&fresh, b.robot.model, *demo).ok());
  for (int l = 0; l < 3; ++l) {
    for (std::size_t r = 0; r < fresh.elements(l).size(); ++r) {
      bool found = false;
      for (std::size_t q = 0; q < s.elements(l).size(); ++q)
        found = found || Psi(fresh.elements(l).values(r), s.elements(l).values(q)) < 1e-4;
      EXPECT_TRUE(found) << "limb " << l << " row " << r;
    }
  }
}

TEST(RoutineExportTest, NaoqiScriptCallsAngleInterpolation) {
  DanceSpace s = testing::LearnedBundledSpace();
  auto text = ExportNaoqiScript(s, s.routines()[0]);
  ASSERT_TRUE(text.ok());
  EXPECT_THAT(*text, HasSubstr("motion.angleInterpolation(NAMES, ANGLES, times, True)"));
  EXPECT_THAT(*text, HasSubstr("\"LHipYawPitch\""));
  EXPECT_THAT(*text, HasSubstr("TIMES = [1.000000, 1.500000, 2.000000, 2.500000]"));
}

TEST(RoutineExportTest, EmptyOrBrokenRoutinesAreErrors) {
  DanceSpace s = testing::LearnedBundledSpace();
  Routine empty{99, "empty", {}, 0};
  EXPECT_FALSE(ExportWebotsMotion(s, empty).ok());
  Routine broken{98, "broken", {{12345, 0.0}}, 0};
  auto r = ExportNaoqiScript(s, broken);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(), HasSubstr("12345"));
}

}  // namespace
}  // namespace odori::space
