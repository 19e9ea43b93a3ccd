#include <gtest/gtest.h>

#include "sim/balance/compensation.h"
#include "sim/balance/leg_ik.h"
#include "sim/balance/support.h"
#include "tests/sim/test_poses.h"

namespace odori::balance {
namespace {

using sim::testing::Feet;
using sim::testing::Nao;
using sim::testing::Set;
using sim::testing::Standing;

TEST(SupportTest, HullMarginsAndClosestPoint) {
  const Polygon square = ConvexHull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {1, 0}});
  ASSERT_EQ(square.size(), 4u);
  EXPECT_NEAR(SignedMargin(square, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(SignedMargin(square, {0.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(SignedMargin(square, {1.5, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(SignedMargin(square, {2, 2}), -std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(ClosestInside(square, {2, 0.5}, 0.1).isApprox(Eigen::Vector2d(0.9, 0.5)));
  EXPECT_TRUE(ClosestInside(square, {2, 2}, 0.1).isApprox(Eigen::Vector2d(0.9, 0.9)));
  EXPECT_TRUE(ClosestInside(square, {0.5, 0.4}, 0.1).isApprox(Eigen::Vector2d(0.5, 0.4)));
  EXPECT_EQ(SignedMargin({}, {0, 0}), -std::numeric_limits<double>::infinity());
}

TEST(SupportTest, NaoFeetAndStandingStance) {
  const auto& feet = Feet();
  ASSERT_EQ(feet.size(), 2u);
  // The foot box is 0.16 x 0.088 m, 3 cm forward of the ankle and 5.6 mm outward.
  EXPECT_NEAR(feet[0].footprint_min.x(), -0.05, 1e-9);
  EXPECT_NEAR(feet[0].footprint_max.x(), 0.11, 1e-9);
  EXPECT_NEAR(feet[0].footprint_max.y() - feet[0].footprint_min.y(), 0.088, 1e-9);
  robot::KinematicsData data(Nao());
  const Stance s = PlaceOnGround(Nao(), feet, Standing(), &data);
  EXPECT_EQ(s.support.size(), 2u);
  EXPECT_EQ(s.polygon.size(), 4u);  // both feet side by side: one rectangle
  EXPECT_GT(s.com_margin(), 0.03);
  EXPECT_NEAR(data.X_WL[feet[1].sole_link].translation().z(), 0.0, 1e-9);
  // Lift the right leg: single support on the left.
  Eigen::VectorXd q = Standing();
  Set(&q, "RHipPitch", -0.4);
  Set(&q, "RKneePitch", 0.8);
  const Stance one = PlaceOnGround(Nao(), feet, q, &data);
  EXPECT_EQ(one.support, std::vector<int>{0});
  auto missing = FindFeet(Nao(), {"l_sole", "x_sole"});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("x_sole"), std::string::npos);
}

TEST(LegIkTest, SmallComMovesConvergeInAFewIterations) {
  const robot::RobotModel& nao = Nao();
  LegIk ik(nao, Feet());
  EXPECT_EQ(ik.leg_positions().size(), 11u);  // RHipYawPitch follows LHipYawPitch
  Eigen::VectorXd q = Standing();
  Set(&q, "LKneePitch", 0.4);
  Set(&q, "RKneePitch", 0.3);
  Set(&q, "LHipPitch", -0.2);
  robot::KinematicsData data(nao);
  const Stance stance = PlaceOnGround(nao, Feet(), q, &data);
  // Moving each leg joint a little must move the COM as the solver predicts: target the COM
  // 2 mm away and check the solver gets there in few iterations with the feet kept.
  Eigen::VectorXd moved = q;
  LegIk::Options options;
  options.max_iterations = 5;
  const double left =
      ik.MoveCom(stance, stance.p_WCom.head<2>() + Eigen::Vector2d(0.002, -0.001), &moved, options);
  EXPECT_LT(left, 1e-4);
  // Upper body untouched.
  for (const char* j : {"HeadYaw", "LShoulderPitch", "RElbowRoll", "LHand"})
    EXPECT_EQ(moved[*nao.FindPosition(j)], q[*nao.FindPosition(j)]) << j;
}

TEST(CompensationTest, StaticCompensationRescuesALeaningPosture) {
  const robot::RobotModel& nao = Nao();
  LegIk ik(nao, Feet());
  Eigen::VectorXd q = Standing();
  Set(&q, "LAnklePitch", 0.55);  // both shins lean back over flat feet
  Set(&q, "RAnklePitch", 0.55);
  Set(&q, "LShoulderPitch", 0.7);
  const StaticResult r = CompensateStatic(ik, q, 0.01);
  EXPECT_LT(r.margin_before, 0.0);
  EXPECT_TRUE(r.balanced) << r.margin_before << " -> " << r.margin_after;
  EXPECT_GE(r.margin_after, 0.0099);
  EXPECT_FALSE(r.changes.empty());
  for (const JointChange& c : r.changes) {
    const bool leg = c.joint.find("Hip") != std::string::npos ||
                     c.joint.find("Knee") != std::string::npos ||
                     c.joint.find("Ankle") != std::string::npos;
    EXPECT_TRUE(leg) << c.joint;
  }
  EXPECT_EQ(r.q[*nao.FindPosition("LShoulderPitch")], 0.7);
  // Both feet still flat on the ground.
  robot::KinematicsData data(nao);
  const Stance after = PlaceOnGround(nao, Feet(), r.q, &data);
  EXPECT_EQ(after.support.size(), 2u);
  // A balanced posture is left alone.
  const StaticResult same = CompensateStatic(ik, Standing(), 0.01);
  EXPECT_TRUE(same.changes.empty());
  EXPECT_EQ(same.q, Standing());
}

TEST(CompensationTest, ZmpOfAStillRobotIsItsComProjection) {
  const robot::RobotModel& nao = Nao();
  LegIk ik(nao, Feet());
  motion::JointTrajectory still;
  Eigen::VectorXd q = Standing();
  Set(&q, "LShoulderPitch", -1.0);
  still.q = q.replicate(1, 50);
  const PlannedBalance b = PlanBalance(ik, still);
  for (std::size_t k = 0; k < b.zmp.size(); ++k)
    EXPECT_LT((b.zmp[k] - b.stances[k].p_WCom.head<2>()).norm(), 1e-9);
}

TEST(CompensationTest, ZmpCompensationPullsAFastSwayInside) {
  const robot::RobotModel& nao = Nao();
  LegIk ik(nao, Feet());
  // The body swaying forward and back on the ankles at 1.5 Hz: the planned ZMP swings past the
  // toes and heels.
  motion::JointTrajectory sway;
  sway.dt = 0.01;
  const int n = 200;
  sway.q.resize(nao.num_positions(), n);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q = Standing();
    const double s = 0.2 * std::sin(2 * M_PI * 1.5 * k * sway.dt) * std::min(1.0, k / 40.0);
    Set(&q, "LAnklePitch", s);
    Set(&q, "RAnklePitch", s);
    sway.q.col(k) = q;
  }
  const motion::JointTrajectory original = sway;
  ZmpOptions options;
  options.margin = 0.01;
  const ZmpResult r = CompensateZmp(ik, &sway, options);
  EXPECT_LT(r.min_margin_before, 0.0);
  EXPECT_GT(r.min_margin_after, r.min_margin_before);
  EXPECT_GE(r.min_margin_after, options.margin - 3 * options.tolerance) << r.iterations;
  EXPECT_FALSE(r.changes.empty());
  // Arms and head untouched.
  for (const char* j : {"HeadPitch", "LShoulderRoll", "RWristYaw"}) {
    const int i = *nao.FindPosition(j);
    EXPECT_EQ(sway.q.row(i), original.q.row(i)) << j;
  }
}

}  // namespace
}  // namespace odori::balance
