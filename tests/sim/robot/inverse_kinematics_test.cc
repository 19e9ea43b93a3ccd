#include "sim/robot/inverse_kinematics.h"

#include <gtest/gtest.h>

#include "sim/robot/kinematics.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::robot {
namespace {

using testing::Nao;

std::vector<int> LeftLeg(const RobotModel& nao) {
  std::vector<int> q;
  for (const char* j : {"LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"})
    q.push_back(*nao.FindPosition(j));
  return q;
}

TEST(InverseKinematicsTest, PoseAlongPathAgreesWithForwardKinematics) {
  const RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = 0.1 * static_cast<double>(i % 5) - 0.2;
  nao.ClampToLimits(&q);
  KinematicsData data(nao);
  ForwardKinematics(nao, q, &data);
  for (const char* link : {"l_sole", "r_sole", "LForeArm", "Head"}) {
    const int l = *nao.FindLink(link);
    const Eigen::Isometry3d X = PoseAlongPath(nao, PathFromRoot(nao, l), q);
    EXPECT_TRUE(X.isApprox(LinkPose(nao, data, link), 1e-12)) << link;
  }
}

TEST(InverseKinematicsTest, ReachesAPoseTheLegCanTake) {
  const RobotModel& nao = Nao();
  const int sole = *nao.FindLink("l_sole");
  // A squatting, slightly turned-out leg: the solver, started from a straight leg, must find
  // where its sole was.
  Eigen::VectorXd goal = nao.ZeroConfiguration();
  goal[*nao.FindPosition("LHipRoll")] = 0.15;
  goal[*nao.FindPosition("LHipPitch")] = -0.6;
  goal[*nao.FindPosition("LKneePitch")] = 1.1;
  goal[*nao.FindPosition("LAnklePitch")] = -0.5;
  goal[*nao.FindPosition("LAnkleRoll")] = -0.15;
  const Eigen::Isometry3d target = PoseAlongPath(nao, PathFromRoot(nao, sole), goal);
  Eigen::VectorXd q = nao.ZeroConfiguration();
  q[*nao.FindPosition("LKneePitch")] = 0.3;  // off the straight-knee singularity
  const IkResult r = SolveLinkPose(nao, sole, target, LeftLeg(nao), &q);
  EXPECT_LT(r.position_error, 1e-6);
  EXPECT_LT(r.rotation_error, 1e-5);
  EXPECT_FALSE(r.at_limit);
  EXPECT_NEAR(q[*nao.FindPosition("LKneePitch")], 1.1, 1e-4);
  // Only the moved joints changed.
  EXPECT_EQ(q[*nao.FindPosition("RKneePitch")], 0.0);
  EXPECT_EQ(q[*nao.FindPosition("LShoulderPitch")], 0.0);
}

TEST(InverseKinematicsTest, AnUnreachableTargetEndsAtTheNearestPoseWithinLimits) {
  const RobotModel& nao = Nao();
  const int sole = *nao.FindLink("l_sole");
  Eigen::Isometry3d target = PoseAlongPath(nao, PathFromRoot(nao, sole), nao.ZeroConfiguration());
  target.translation().z() -= 0.05;  // 5 cm below the straight leg's reach
  Eigen::VectorXd q = nao.ZeroConfiguration();
  q[*nao.FindPosition("LKneePitch")] = 0.5;
  const IkResult r = SolveLinkPose(nao, sole, target, LeftLeg(nao), &q);
  EXPECT_NEAR(r.position_error, 0.05, 2e-3);
  EXPECT_LT(q[*nao.FindPosition("LKneePitch")], 0.05);  // straightened
  for (int i : LeftLeg(nao)) {
    const Joint& j = nao.joints()[nao.position_joints()[i]];
    EXPECT_GE(q[i], j.lower);
    EXPECT_LE(q[i], j.upper);
  }
}

}  // namespace
}  // namespace odori::robot
