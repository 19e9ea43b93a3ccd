#include "server/observe/bvh.h"

#include <gtest/gtest.h>

#include <string>

namespace odori::observe {
namespace {

// A two-joint skeleton, two frames; the second moves and turns.
const std::string kBvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.008333
0 0 0 0 0 0 0 0 0
1 2 3 90 0 0 0 90 0
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(BvhTest, SkeletonChannelsAndFrames) {
  auto m = ParseBvh(kBvh, "dance.bvh");
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  ASSERT_EQ(m->joints.size(), 3u);
  EXPECT_EQ(m->joints[1].name, "Spine");
  EXPECT_EQ(m->joints[1].parent, 0);
  EXPECT_EQ(m->joints[1].first_channel, 6);
  EXPECT_TRUE(m->joints[2].end_site);
  EXPECT_EQ(m->joints[2].name, "Spine_end");
  EXPECT_EQ(m->channels(), 9);
  EXPECT_EQ(m->frames.rows(), 2);
  EXPECT_NEAR(m->frame_time, 0.008333, 1e-12);
  EXPECT_EQ(m->Find("Spine"), 1);
  EXPECT_EQ(m->Find("Head"), -1);
}

TEST(BvhTest, ForwardKinematicsComposesChannelsInFileOrder) {
  auto m = ParseBvh(kBvh, "dance.bvh");
  ASSERT_TRUE(m.ok());
  auto rest = JointPoses(*m, 0);
  EXPECT_TRUE(rest[2].translation().isApprox(Eigen::Vector3d(0, 15, 0)));
  auto moved = JointPoses(*m, 1);
  // Hips at (1, 2, 3) turned 90 degrees about z: the spine's offset (0, 10, 0) points along -x.
  EXPECT_TRUE(moved[0].translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_LT((moved[1].translation() - Eigen::Vector3d(-9, 2, 3)).norm(), 1e-9);
  // The spine's 90 degrees about its x turns (0, 5, 0) to (0, 0, 5); the hips' z leaves that.
  EXPECT_LT((moved[2].translation() - Eigen::Vector3d(-9, 2, 8)).norm(), 1e-9);
}

TEST(BvhTest, AJointsNameIsTheRestOfItsLine) {
  // 3ds Max writes Biped names with spaces; a brace on the same line ends the name.
  auto m = ParseBvh(Replace(Replace(kBvh, "ROOT Hips", "ROOT Bip01  Pelvis"), "JOINT Spine\n  {",
                            "JOINT Bip01 Spine {"),
                    "biped.bvh");
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  EXPECT_EQ(m->joints[0].name, "Bip01 Pelvis");
  EXPECT_EQ(m->joints[1].name, "Bip01 Spine");
  EXPECT_EQ(m->joints[2].name, "Bip01 Spine_end");
  EXPECT_EQ(m->Find("Bip01 Spine"), 1);
  // A name alone on its line, its brace missing, is still refused there.
  auto open = ParseBvh(Replace(kBvh, "JOINT Spine\n  {", "JOINT Spine\n"), "biped.bvh");
  ASSERT_FALSE(open.ok());
  EXPECT_EQ(open.error().where, "biped.bvh:8");  // where OFFSET came instead
  EXPECT_NE(open.error().message.find("expected '{' after joint Spine"), std::string::npos)
      << open.error().ToString();
}

TEST(BvhTest, MalformedFilesAreNamedByLine) {
  struct Case {
    std::string text, where, says;
  };
  const std::vector<Case> cases = {
      {Replace(kBvh, "MOTION", "NOTION"), "dance.bvh:16", "expected MOTION"},
      {Replace(kBvh, "Zrotation Xrotation Yrotation\n    End", "Zrotation Xrot Yrotation\n    End"),
       "dance.bvh:9", "'Xrot' is not a channel"},
      {Replace(kBvh, "1 2 3 90 0 0 0 90 0", "1 2 3 90 0 0 0 90"), "dance.bvh:20",
       "frame 2 has 8 values, the skeleton 9 channels"},
      {Replace(kBvh, "1 2 3 90 0 0 0 90 0", "1 2 three 90 0 0 0 90 0"), "dance.bvh:20",
       "'three' is not a number"},
      {Replace(kBvh, "Frames: 2", "Frames: 3"), "dance.bvh:20", "announces 3 frames but has 2"},
      {Replace(kBvh, "Frame Time: 0.008333", "Frame Time: 0"), "dance.bvh:18",
       "frame time must be a positive"},
      {Replace(kBvh, "  }\n}\nMOTION", "  }\nMOTION"), "dance.bvh:15", "unexpected 'MOTION'"},
      {"", "dance.bvh:1", "expected HIERARCHY"},
      {kBvh.substr(0, kBvh.find("MOTION")), "dance.bvh:15", "expected MOTION"},
  };
  for (const Case& c : cases) {
    auto m = ParseBvh(c.text, "dance.bvh");
    ASSERT_FALSE(m.ok()) << c.says;
    EXPECT_EQ(m.error().where, c.where) << c.says << ": " << m.error().ToString();
    EXPECT_NE(m.error().message.find(c.says), std::string::npos) << m.error().ToString();
  }
}

}  // namespace
}  // namespace odori::observe
