#include "sim/robot/kinematics.h"

#include <gtest/gtest.h>

#include <numbers>

#include "tests/sim/robot/test_robot.h"

namespace odori::robot {
namespace {

using testing::Nao;

// Link lengths of the NAO H25 (Aldebaran "Links" page), metres.
constexpr double kNeckOffsetZ = 0.1265;
constexpr double kShoulderOffsetY = 0.098, kShoulderOffsetZ = 0.100;
constexpr double kUpperArm = 0.105, kElbowOffsetY = 0.015, kLowerArm = 0.05595;
constexpr double kHandOffsetX = 0.05775, kHandOffsetZ = 0.01231;
constexpr double kHipOffsetY = 0.050, kHipOffsetZ = 0.085;
constexpr double kThigh = 0.100, kTibia = 0.1029, kFootHeight = 0.04511;

Eigen::Vector3d At(const RobotModel& m, const KinematicsData& d, const char* link) {
  return LinkPose(m, d, link).translation();
}

TEST(KinematicsTest, ZeroPoseMatchesHandComputedLinkLengths) {
  const RobotModel& nao = Nao();
  KinematicsData data(nao);
  ForwardKinematics(nao, nao.ZeroConfiguration(), &data);
  // Head: straight above the torso by the neck offset.
  EXPECT_TRUE(At(nao, data, "Head").isApprox(Eigen::Vector3d(0, 0, kNeckOffsetZ), 1e-12));
  // Hands: arms point forward at the zero pose.
  const double hand_x = kUpperArm + kLowerArm + kHandOffsetX;
  const double hand_y = kShoulderOffsetY + kElbowOffsetY;
  const double hand_z = kShoulderOffsetZ - kHandOffsetZ;
  EXPECT_LT((At(nao, data, "l_gripper") - Eigen::Vector3d(hand_x, hand_y, hand_z)).norm(), 1e-12);
  EXPECT_LT((At(nao, data, "r_gripper") - Eigen::Vector3d(hand_x, -hand_y, hand_z)).norm(), 1e-12);
  // Feet: straight below the hips.
  const double sole_z = -(kHipOffsetZ + kThigh + kTibia + kFootHeight);
  EXPECT_LT((At(nao, data, "l_sole") - Eigen::Vector3d(0, kHipOffsetY, sole_z)).norm(), 1e-12);
  EXPECT_LT((At(nao, data, "r_sole") - Eigen::Vector3d(0, -kHipOffsetY, sole_z)).norm(), 1e-12);
  EXPECT_NEAR(sole_z, -0.33301, 1e-9);  // torso height above the soles (facts file)
}

TEST(KinematicsTest, ShoulderPitchNinetyDegreesPointsTheArmDown) {
  const RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  q[*nao.FindPosition("LShoulderPitch")] = std::numbers::pi / 2;
  KinematicsData data(nao);
  ForwardKinematics(nao, q, &data);
  // A +90 degree turn about y sends the arm's forward (x) reach to -z and its -z offset to -x.
  const Eigen::Vector3d expected(-kHandOffsetZ, kShoulderOffsetY + kElbowOffsetY,
                                 kShoulderOffsetZ - (kUpperArm + kLowerArm + kHandOffsetX));
  EXPECT_LT((At(nao, data, "l_gripper") - expected).norm(), 1e-12);
  // The right arm did not move.
  EXPECT_NEAR(At(nao, data, "r_gripper").x(), kUpperArm + kLowerArm + kHandOffsetX, 1e-12);
}

TEST(KinematicsTest, KneeBendLiftsTheFootByTheTibiaGeometry) {
  const RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  const double knee = 0.6;
  q[*nao.FindPosition("LKneePitch")] = knee;
  KinematicsData data(nao);
  ForwardKinematics(nao, q, &data);
  // Positive knee pitch swings the shank backwards (-x) about the knee.
  const double leg = kTibia + kFootHeight;
  const Eigen::Vector3d knee_point(0, kHipOffsetY, -(kHipOffsetZ + kThigh));
  const Eigen::Vector3d expected =
      knee_point + Eigen::Vector3d(-leg * std::sin(knee), 0, -leg * std::cos(knee));
  EXPECT_LT((At(nao, data, "l_sole") - expected).norm(), 1e-12);
}

TEST(KinematicsTest, CentreOfMassMatchesTheFactsFile) {
  const RobotModel& nao = Nao();
  EXPECT_NEAR(nao.total_mass(), 5.30535, 1e-5);  // the facts file rounds to 10 mg
  KinematicsData data(nao);
  ForwardKinematics(nao, nao.ZeroConfiguration(), &data);
  EXPECT_NEAR(data.p_WCom.x(), 0.02118, 5e-5);
  EXPECT_NEAR(data.p_WCom.y(), 0.0, 1e-6);
  EXPECT_NEAR(data.p_WCom.z(), -0.03555, 5e-5);
  // 0.2975 m above the soles.
  EXPECT_NEAR(data.p_WCom.z() - At(nao, data, "l_sole").z(), 0.29746, 5e-5);
}

TEST(KinematicsTest, CentreOfMassFollowsTheRootPose) {
  const RobotModel& nao = Nao();
  KinematicsData a(nao), b(nao);
  ForwardKinematics(nao, nao.ZeroConfiguration(), &a);
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  X_WR.translation() = Eigen::Vector3d(1, 2, 0.333);
  X_WR.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ForwardKinematics(nao, nao.ZeroConfiguration(), &b, X_WR);
  EXPECT_LT((b.p_WCom - X_WR * a.p_WCom).norm(), 1e-12);
}

TEST(KinematicsTest, RightHipYawPitchFollowsTheLeftMirrored) {
  const RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  q[*nao.FindPosition("LHipYawPitch")] = -0.5;
  q[*nao.FindPosition("RHipYawPitch")] = 0.3;  // ignored: the robot has one motor for both
  KinematicsData data(nao);
  ForwardKinematics(nao, q, &data);
  const Eigen::Vector3d l = At(nao, data, "l_sole"), r = At(nao, data, "r_sole");
  EXPECT_NEAR(l.x(), r.x(), 1e-12);
  EXPECT_NEAR(l.y(), -r.y(), 1e-12);
  EXPECT_NEAR(l.z(), r.z(), 1e-12);
  EXPECT_GT(std::abs(l.x()), 1e-3);  // the legs did move
  nao.ApplyMimic(&q);
  EXPECT_EQ(q[*nao.FindPosition("RHipYawPitch")], -0.5);
}

TEST(RobotModelTest, ConfigurationFromNamesRejectsBadJoints) {
  const RobotModel& nao = Nao();
  auto q = nao.ConfigurationFrom({{"HeadYaw", 0.5}, {"LHipYawPitch", -0.2}});
  ASSERT_TRUE(q.ok());
  EXPECT_EQ((*q)[*nao.FindPosition("HeadYaw")], 0.5);
  EXPECT_EQ((*q)[*nao.FindPosition("RHipYawPitch")], -0.2);  // follows its master
  struct Case {
    std::vector<std::pair<std::string, double>> values;
    const char* expected;
  };
  const Case cases[] = {
      {{{"Tail", 0.1}}, "joint 'Tail': robot 'NaoH25V50' has no movable joint"},
      {{{"l_sole_fixed", 0.1}}, "no movable joint"},
      {{{"HeadYaw", 0.1}, {"HeadYaw", 0.2}}, "given twice"},
      {{{"HeadPitch", std::nan("")}}, "joint 'HeadPitch': value is not a finite number"},
  };
  for (const Case& c : cases) {
    auto r = nao.ConfigurationFrom(c.values);
    ASSERT_FALSE(r.ok()) << c.expected;
    EXPECT_NE(r.error().ToString().find(c.expected), std::string::npos) << r.error().ToString();
  }
}

TEST(KinematicsTest, UnknownLinkNameThrows) {
  const RobotModel& nao = Nao();
  KinematicsData data(nao);
  EXPECT_THROW(LinkPose(nao, data, "tail"), std::invalid_argument);
}

}  // namespace
}  // namespace odori::robot
