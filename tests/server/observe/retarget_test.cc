#include "server/observe/retarget.h"

#include <gtest/gtest.h>

#include <numbers>
#include <sstream>

#include "tests/sim/robot/test_robot.h"

namespace odori::observe {
namespace {

using robot::testing::Nao;
constexpr double kDeg = std::numbers::pi / 180.0;

// A y-up capture facing +z (left is +x), CMU names, arms out sideways and legs down at rest.
// Each frame gives (z, x, y) rotations in degrees for: LeftArm, LeftForeArm, LeftUpLeg.
std::string Capture(const std::vector<std::array<double, 9>>& frames,
                    const std::string& prefix = "") {
  std::ostringstream b;
  auto joint = [&](const std::string& name, double x, double y, double z, const std::string& body) {
    return " JOINT " + prefix + name + "\n {\n  OFFSET " + std::to_string(x) + " " +
           std::to_string(y) + " " + std::to_string(z) +
           "\n  CHANNELS 3 Zrotation Xrotation Yrotation\n" + body + " }\n";
  };
  auto end = [](double x, double y) {
    return "  End Site\n  {\n   OFFSET " + std::to_string(x) + " " + std::to_string(y) +
           " 0\n  }\n";
  };
  b << "HIERARCHY\nROOT " << prefix << "Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition "
    << "Zposition Zrotation Xrotation Yrotation\n";
  b << joint("Spine", 0, 10, 0, joint("Neck", 0, 40, 0, end(0, 10)));
  for (const auto& [side, s] : {std::pair<std::string, double>{"Left", 1}, {"Right", -1}}) {
    b << joint(
        side + "Arm", 15 * s, 45, 0,
        joint(side + "ForeArm", 25 * s, 0, 0, joint(side + "Hand", 22 * s, 0, 0, end(8 * s, 0))));
    b << joint(side + "UpLeg", 9 * s, 0, 0,
               joint(side + "Leg", 0, -40, 0, joint(side + "Foot", 0, -40, 0, end(0, -5))));
  }
  b << "}\nMOTION\nFrames: " << frames.size() << "\nFrame Time: 0.01\n";
  // Channel order: Hips(6) Spine Neck LeftArm LeftForeArm LeftHand LeftUpLeg LeftLeg LeftFoot
  // RightArm RightForeArm RightHand RightUpLeg RightLeg RightFoot (3 each).
  for (const auto& f : frames) {
    b << "0 0 0 0 0 0  0 0 0  0 0 0  " << f[0] << ' ' << f[1] << ' ' << f[2] << "  " << f[3] << ' '
      << f[4] << ' ' << f[5] << "  0 0 0  " << f[6] << ' ' << f[7] << ' ' << f[8]
      << "  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n";
  }
  return b.str();
}

double At(const Eigen::VectorXd& q, const char* joint) { return q[*Nao().FindPosition(joint)]; }

TEST(RetargetTest, KnownPosesGiveHandComputedAngles) {
  // 0: left arm forward (rest +x turned -90 about y), left thigh raised 60 deg forward.
  // 1: left arm down (-90 about z).
  // 2: left arm sideways (rest), elbow bent 80 deg upward with the arm forward.
  auto motion = ParseBvh(Capture({{0, 0, -90, 0, 0, 0, 0, -60, 0},
                                  {-90, 0, 0, 0, 0, 0, 0, 0, 0},
                                  {0, 0, -90, 80, 0, 0, 0, 0, 0}}),
                         "known.bvh");
  ASSERT_TRUE(motion.ok()) << motion.error().ToString();
  auto map = MapSkeleton(*motion);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  RetargetReport report;
  const auto q = Retarget(*motion, *map, Nao(), &report);
  ASSERT_EQ(q.size(), 3u);
  // Arm forward: NAO's zero pose.
  EXPECT_NEAR(At(q[0], "LShoulderPitch"), 0.0, 1e-3);
  EXPECT_NEAR(At(q[0], "LShoulderRoll"), 0.0, 1e-3);
  // Thigh 60 deg forward: HipPitch -60 deg, knee straight, the ankle undoes it (to its limit).
  EXPECT_NEAR(At(q[0], "LHipPitch"), -60 * kDeg, 1e-3);
  EXPECT_NEAR(At(q[0], "LKneePitch"), 0.0, 1e-3);
  EXPECT_NEAR(At(q[0], "LAnklePitch"), Nao().joints()[*Nao().FindJoint("LAnklePitch")].upper, 1e-9);
  // Arm down: ShoulderPitch +90 deg.
  EXPECT_NEAR(At(q[1], "LShoulderPitch"), 90 * kDeg, 1e-3);
  EXPECT_NEAR(At(q[1], "LShoulderRoll"), 0.0, 1e-3);
  // Forearm 80 deg up from a forward arm: ElbowYaw -90 deg, ElbowRoll -80 deg.
  EXPECT_NEAR(At(q[2], "LShoulderPitch"), 0.0, 1e-3);
  EXPECT_NEAR(At(q[2], "LElbowYaw"), -90 * kDeg, 2e-3);
  EXPECT_NEAR(At(q[2], "LElbowRoll"), -80 * kDeg, 1e-3);
  // A straight arm is past NAO's elbow (it stops 2 deg short): reported, and small.
  EXPECT_GT(report.frames_at_limit["LElbowRoll"], 0);
  EXPECT_LT(report.worst_bone_error["LForeArm"], 3 * kDeg);
  // The right arm hangs sideways at rest: past NAO's 76 deg shoulder roll, 14 deg short.
  EXPECT_NEAR(At(q[0], "RShoulderRoll"), Nao().joints()[*Nao().FindJoint("RShoulderRoll")].lower,
              1e-9);
  EXPECT_NEAR(report.worst_bone_error["RBicep"], 90 * kDeg - 1.3265, 2e-3);
}

TEST(RetargetTest, NamingSchemesAndTables) {
  auto mixamo = ParseBvh(Capture({{0, 0, 0, 0, 0, 0, 0, 0, 0}}, "mixamorig:"), "mixamo.bvh");
  ASSERT_TRUE(mixamo.ok()) << mixamo.error().ToString();
  auto map = MapSkeleton(*mixamo);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  EXPECT_EQ(map->left_forearm, "mixamorig:LeftForeArm");
  auto plain = ParseBvh(Capture({{0, 0, 0, 0, 0, 0, 0, 0, 0}}), "plain.bvh");
  std::map<std::string, std::string> table = {{"hips", "Hips"},
                                              {"neck", "Neck"},
                                              {"left_upper_arm", "LeftArm"},
                                              {"left_forearm", "LeftForeArm"},
                                              {"left_hand", "LeftHand"},
                                              {"right_upper_arm", "RightArm"},
                                              {"right_forearm", "RightForeArm"},
                                              {"right_hand", "RightHand"},
                                              {"left_thigh", "LeftUpLeg"},
                                              {"left_shin", "LeftLeg"},
                                              {"left_foot", "LeftFoot"},
                                              {"right_thigh", "RightUpLeg"},
                                              {"right_shin", "RightLeg"},
                                              {"right_foot", "RightFoot"}};
  EXPECT_TRUE(MapSkeleton(*plain, table).ok());
  table["left_hand"] = "LeftPaw";
  auto bad = MapSkeleton(*plain, table);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("LeftPaw"), std::string::npos);
  // A skeleton no scheme fits says which roles are missing.
  auto odd = ParseBvh(
      "HIERARCHY\nROOT Pelvis\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.01\n\n",
      "odd.bvh");
  ASSERT_TRUE(odd.ok()) << odd.error().ToString();
  auto none = MapSkeleton(*odd);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("left_forearm"), std::string::npos);
}

}  // namespace
}  // namespace odori::observe
