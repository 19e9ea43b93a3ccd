#include "sim/robot/urdf_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "tests/sim/robot/test_robot.h"

namespace odori::robot {
namespace {

using ::testing::HasSubstr;
using testing::Nao;

constexpr const char* kNaoJoints[] = {
    "HeadYaw",     "HeadPitch",  "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
    "LWristYaw",   "LHand",      "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll",
    "RWristYaw",   "RHand",      "LHipYawPitch",   "LHipRoll",      "LHipPitch", "LKneePitch",
    "LAnklePitch", "LAnkleRoll", "RHipYawPitch",   "RHipRoll",      "RHipPitch", "RKneePitch",
    "RAnklePitch", "RAnkleRoll"};

TEST(UrdfLoaderTest, NaoHasThePapersTwentySixJoints) {
  const RobotModel& nao = Nao();
  EXPECT_EQ(nao.name(), "NaoH25V50");
  EXPECT_EQ(nao.num_positions(), 26);
  for (const char* name : kNaoJoints) EXPECT_TRUE(nao.FindPosition(name)) << name;
}

TEST(UrdfLoaderTest, NaoLimitsAndMimicComeFromTheFacts) {
  const RobotModel& nao = Nao();
  const Joint& head_pitch = nao.joints()[*nao.FindJoint("HeadPitch")];
  EXPECT_DOUBLE_EQ(head_pitch.lower, -0.671952);
  EXPECT_DOUBLE_EQ(head_pitch.upper, 0.514872);
  EXPECT_DOUBLE_EQ(head_pitch.velocity, 7.19407);
  EXPECT_DOUBLE_EQ(head_pitch.effort, 1.532);
  const Joint& hand = nao.joints()[*nao.FindJoint("LHand")];
  EXPECT_EQ(hand.lower, 0.0);
  EXPECT_EQ(hand.upper, 1.0);
  const Joint& r_hyp = nao.joints()[*nao.FindJoint("RHipYawPitch")];
  ASSERT_TRUE(r_hyp.mimic);
  EXPECT_EQ(nao.joints()[r_hyp.mimic->master].name, "LHipYawPitch");
  EXPECT_EQ(r_hyp.mimic->multiplier, 1.0);
  EXPECT_TRUE(r_hyp.axis.isApprox(Eigen::Vector3d(0, 0.707106, 0.707106).normalized(), 1e-9));
}

TEST(UrdfLoaderTest, LinksAreDepthFirstWithChildrenInNameOrder) {
  const RobotModel& nao = Nao();
  EXPECT_EQ(nao.links()[0].name, "torso");
  // Parents precede children; joint i carries link i + 1.
  for (std::size_t j = 0; j < nao.joints().size(); ++j) {
    EXPECT_EQ(nao.joints()[j].child_link, static_cast<int>(j) + 1);
    EXPECT_LT(nao.joints()[j].parent_link, nao.joints()[j].child_link);
  }
  // The torso's children in name order: HeadYaw < LHipYawPitch < LShoulderPitch < ...
  std::vector<std::string> torso_children;
  for (int j : nao.links()[0].child_joints) torso_children.push_back(nao.joints()[j].name);
  EXPECT_TRUE(std::is_sorted(torso_children.begin(), torso_children.end()));
  EXPECT_EQ(torso_children.front(), "HeadYaw");
}

TEST(UrdfLoaderTest, PrimitiveShapesAndSidesAreLoaded) {
  const RobotModel& nao = Nao();
  const Link& foot = nao.links()[*nao.FindLink("l_ankle")];
  ASSERT_EQ(foot.collisions.size(), 1u);
  EXPECT_EQ(foot.collisions[0].kind, Shape::Kind::kBox);
  EXPECT_NEAR(foot.collisions[0].X_LS.translation().z() - foot.collisions[0].size.z() / 2, -0.04511,
              1e-9);
  ASSERT_EQ(foot.visuals.size(), 1u);
  EXPECT_EQ(foot.visuals[0].material, "left");
  EXPECT_EQ(nao.links()[*nao.FindLink("r_ankle")].visuals[0].material, "right");
}

constexpr const char* kTwoLinks = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename="package://arm/meshes/base.stl"/></geometry></visual></link>
  <link name="tip"/>
  <joint name="j" type="JOINT_TYPE"><parent link="base"/><child link="tip"/>
    <axis xyz="0 0 1"/><limit lower="LOWER" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

std::string TwoLinks(const std::string& type, const std::string& lower = "-1") {
  std::string s = kTwoLinks;
  s.replace(s.find("JOINT_TYPE"), 10, type);
  s.replace(s.find("LOWER"), 5, lower);
  return s;
}

TEST(UrdfLoaderTest, MissingMeshLoadsWithAWarning) {
  auto loaded = LoadUrdfString(TwoLinks("revolute"), "arm.urdf", "/nonexistent");
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_EQ(loaded->model.num_positions(), 1);
  EXPECT_TRUE(loaded->model.links()[0].visuals.empty());
  ASSERT_EQ(loaded->warnings.size(), 1u);
  EXPECT_THAT(loaded->warnings[0], HasSubstr("meshes/base.stl"));
  EXPECT_THAT(loaded->warnings[0], HasSubstr("not found"));
}

struct BadUrdf {
  const char* label;
  std::string xml;
  const char* expected;
};

TEST(UrdfLoaderTest, MalformedUrdfNamesTheFileAndTheProblem) {
  const std::vector<BadUrdf> cases = {
      {"not xml", "<robot name='x'><link name='a'>", "malformed URDF"},
      {"no robot", "<?xml version='1.0'?><nothing/>", "malformed URDF"},
      {"floating joint", TwoLinks("floating"), "unsupported joint type"},
      {"inverted limit", TwoLinks("revolute", "2"), "lower"},
  };
  for (const BadUrdf& c : cases) {
    auto loaded = LoadUrdfString(c.xml, "bad.urdf", ".");
    ASSERT_FALSE(loaded.ok()) << c.label;
    EXPECT_THAT(loaded.error().ToString(), HasSubstr("bad.urdf")) << c.label;
    EXPECT_THAT(loaded.error().ToString(), HasSubstr(c.expected)) << c.label;
  }
}

TEST(UrdfLoaderTest, MissingFileIsAnError) {
  auto loaded = LoadUrdfFile("/nonexistent/robot.urdf");
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.error().ToString(), HasSubstr("/nonexistent/robot.urdf"));
}

}  // namespace
}  // namespace odori::robot
