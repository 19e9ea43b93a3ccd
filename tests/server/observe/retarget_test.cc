#include "server/observe/retarget.h"

#include <gtest/gtest.h>

#include <numbers>
#include <sstream>

#include "sim/robot/coupling_limits.h"
#include "tests/server/observe/synthetic_skeleton.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::observe {
namespace {

using robot::testing::Nao;
constexpr double kDeg = std::numbers::pi / 180.0;

// A y-up capture facing +z (left is +x), CMU names, arms out sideways and legs down at rest.
// Each frame gives (z, x, y) rotations in degrees for: LeftArm, LeftForeArm, LeftUpLeg; then the
// neck's turn about the vertical (to the left) and the head's nod about the left axis (down).
std::string Capture(const std::vector<std::array<double, 11>>& frames,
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
  b << joint("Spine", 0, 10, 0, joint("Neck", 0, 40, 0, joint("Head", 0, 10, 0, end(0, 10))));
  for (const auto& [side, s] : {std::pair<std::string, double>{"Left", 1}, {"Right", -1}}) {
    b << joint(
        side + "Arm", 15 * s, 45, 0,
        joint(side + "ForeArm", 25 * s, 0, 0, joint(side + "Hand", 22 * s, 0, 0, end(8 * s, 0))));
    b << joint(side + "UpLeg", 9 * s, 0, 0,
               joint(side + "Leg", 0, -40, 0, joint(side + "Foot", 0, -40, 0, end(0, -5))));
  }
  b << "}\nMOTION\nFrames: " << frames.size() << "\nFrame Time: 0.01\n";
  // Channel order: Hips(6) Spine Neck Head LeftArm LeftForeArm LeftHand LeftUpLeg LeftLeg
  // LeftFoot RightArm RightForeArm RightHand RightUpLeg RightLeg RightFoot (3 each).
  for (const auto& f : frames) {
    b << "0 0 0 0 0 0  0 0 0  0 0 " << f[9] << "  0 " << f[10] << " 0  " << f[0] << ' ' << f[1] << ' ' << f[2] << "  " << f[3] << ' '
      << f[4] << ' ' << f[5] << "  0 0 0  " << f[6] << ' ' << f[7] << ' ' << f[8]
      << "  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0  0 0 0\n";
  }
  return b.str();
}

double At(const Eigen::VectorXd& q, const char* joint) { return q[*Nao().FindPosition(joint)]; }

const robot::CouplingLimits& NaoCouplings() {
  static const robot::CouplingLimits limits = [] {
    auto l = robot::CouplingLimits::LoadFile(std::string(ODORI_TEST_DATA_DIR) +
                                             "/robots/nao/coupling_limits.json");
    if (!l.ok()) ADD_FAILURE() << l.error().ToString();
    return *l;
  }();
  return limits;
}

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
  const auto q = Retarget(*motion, *map, Nao(), NaoCouplings(), &report);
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
  // The head faces forward throughout.
  for (const auto& frame : q) {
    EXPECT_NEAR(At(frame, "HeadYaw"), 0.0, 1e-9);
    EXPECT_NEAR(At(frame, "HeadPitch"), 0.0, 1e-9);
  }
}

TEST(RetargetTest, TheHeadLooksWhereTheFaceDoesWithinTheAntiCollisionTable) {
  // 0: turned 30 deg left. 1: nodding 20 deg down. 2: turned 80 deg left and nodding 25 deg
  // down, which would hit the shoulder: NAO's table allows 13.17 deg there.
  auto motion = ParseBvh(Capture({{0, 0, 0, 0, 0, 0, 0, 0, 0, 30, 0},
                                  {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 20},
                                  {0, 0, 0, 0, 0, 0, 0, 0, 0, 80, 25}}),
                         "head.bvh");
  ASSERT_TRUE(motion.ok()) << motion.error().ToString();
  auto map = MapSkeleton(*motion);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  RetargetReport report;
  const auto q = Retarget(*motion, *map, Nao(), NaoCouplings(), &report);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_NEAR(At(q[0], "HeadYaw"), 30 * kDeg, 1e-9);
  EXPECT_NEAR(At(q[0], "HeadPitch"), 0.0, 1e-9);
  EXPECT_NEAR(At(q[1], "HeadYaw"), 0.0, 1e-9);
  EXPECT_NEAR(At(q[1], "HeadPitch"), 20 * kDeg, 1e-9);
  EXPECT_NEAR(At(q[2], "HeadYaw"), 80 * kDeg, 1e-9);
  const double allowed = 17.19 - (80 - 62.45) / (87.49 - 62.45) * (17.19 - 11.46);
  EXPECT_NEAR(At(q[2], "HeadPitch"), allowed * kDeg, 1e-4);
  EXPECT_EQ(report.frames_coupled["HeadPitch"], 1);
  EXPECT_NEAR(report.worst_bone_error["Head"], (25 - allowed) * kDeg, 1e-3);
  EXPECT_TRUE(NaoCouplings().Check(Nao(), q[2]).empty());
}

TEST(RetargetTest, ACaptureWhoseRestPoseLiesFlatFacesWhereItsStandingFrameDoes) {
  // Rokoko's exports: every bone along x at rest, the figure stood up by frame 0's channels; in
  // frame 1 the neck turns 30 degrees to the left. The face is read in frame 0, so the head
  // looks ahead there and 30 degrees left in frame 1.
  const testing::SlotNames names{{{"hips", "Hips"},
                                  {"neck", "Neck"},
                                  {"head", "Head"},
                                  {"upper_arm", "LeftArm"},
                                  {"forearm", "LeftForeArm"},
                                  {"hand", "LeftHand"},
                                  {"thigh", "LeftUpLeg"},
                                  {"shin", "LeftLeg"},
                                  {"foot", "LeftFoot"}},
                                 [](const std::string& n) { return "Right" + n.substr(4); },
                                 ""};
  auto motion = ParseBvh(
      testing::RotatedFramesBvh([&](const std::string& key, int i) { return names(key, i); }, 30),
      "rokoko.bvh");
  ASSERT_TRUE(motion.ok()) << motion.error().ToString();
  auto map = MapSkeleton(*motion);
  ASSERT_TRUE(map.ok()) << map.error().ToString();
  ASSERT_EQ(map->reference_frame, 0);
  RetargetReport report;
  const auto q = Retarget(*motion, *map, Nao(), NaoCouplings(), &report);
  ASSERT_EQ(q.size(), 2u);
  EXPECT_NEAR(At(q[0], "HeadYaw"), 0.0, 1e-6);
  EXPECT_NEAR(At(q[0], "HeadPitch"), 0.0, 1e-6);
  EXPECT_NEAR(At(q[1], "HeadYaw"), 30 * kDeg, 1e-6);
  EXPECT_NEAR(At(q[1], "HeadPitch"), 0.0, 1e-6);
}

}  // namespace
}  // namespace odori::observe
