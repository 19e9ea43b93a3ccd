#include "server/observe/leg_retarget.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "tests/server/observe/nao_feet.h"
#include "tests/server/space/test_space.h"

namespace odori::observe {
namespace {

constexpr double kLeg = 0.85;  // the dancer's leg, m
constexpr double kDeg = std::numbers::pi / 180.0;

const space::testing::Bundled& Nao() { return space::testing::BundledCase(); }

double At(const Eigen::VectorXd& q, const char* joint) {
  return q[*Nao().robot.model.FindPosition(joint)];
}

// A dancer standing upright facing +x, hips 0.1 m apart and 0.85 m over the floor.
struct Upright {
  Eigen::Vector3d left_hip{0, 0.05, 0.85}, right_hip{0, -0.05, 0.85};
  Eigen::Vector3d left_ankle{0, 0.05, 0}, right_ankle{0, -0.05, 0};
  Eigen::Matrix3d R_GB = Eigen::Matrix3d::Identity(), R_GH = Eigen::Matrix3d::Identity();
};

TEST(StanceTest, FeetStayWithinTheStanceAndSlideNoFasterThanItAllows) {
  const StanceLimits limits;
  Stance stance(0.0, kLeg, limits);
  Upright d;
  d.left_ankle.x() = 0.5 * kLeg;    // a long stride ahead
  d.right_ankle.y() = 0.25 * kLeg;  // the right foot crossing under the left hip
  // One second in: each ankle has slid `slide` leg lengths from under its hip.
  DancerFeet feet =
      stance.Place(1.0, d.left_hip, d.right_hip, d.left_ankle, d.right_ankle, d.R_GB, d.R_GH);
  EXPECT_NEAR(feet.left_ankle.head<2>().norm(), limits.slide * kLeg, 1e-9);
  EXPECT_NEAR(feet.left_ankle.x(), limits.slide * kLeg, 1e-9);
  EXPECT_NEAR(feet.right_ankle.y(), limits.slide * kLeg, 1e-9);
  // Long after: as far as the stance goes, the stride cut to `forward` and the crossing foot
  // stopped `inward` past its hip.
  feet = stance.Place(30.0, d.left_hip, d.right_hip, d.left_ankle, d.right_ankle, d.R_GB, d.R_GH);
  EXPECT_NEAR(feet.left_ankle.x(), limits.forward * kLeg, 1e-9);
  EXPECT_NEAR(feet.left_ankle.y(), 0.0, 1e-9);
  EXPECT_NEAR(feet.right_ankle.y(), limits.inward * kLeg, 1e-9);
  // Along the floor only; the floor is the hips' middle 0.85 m up.
  EXPECT_NEAR(feet.left_ankle.z(), 0.0, 1e-9);
  EXPECT_NEAR(feet.floor_depth, 0.85, 1e-9);
  EXPECT_EQ(feet.min_depth, limits.crouch);
  EXPECT_EQ(feet.max_depth, limits.stretch);
}

TEST(StanceTest, ALiftedFootIsPutDownAndBothSolesStandFlatOnOneFloor) {
  // The left foot kicked up ahead and out, the dancer leaning 30 degrees: NAO stands on both
  // feet, its torso leaning no more than `tilt`.
  const StanceLimits limits;
  Stance stance(0.0, kLeg, limits);
  Upright d;
  d.left_ankle = Eigen::Vector3d(0.4, 0.4, 0.6);
  d.R_GB = Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d R_GB = LimitTilt(d.R_GB, limits.tilt);
  const DancerFeet feet =
      stance.Place(20.0, d.left_hip, d.right_hip, d.left_ankle, d.right_ankle, R_GB, d.R_GH);
  Eigen::VectorXd q = Nao().robot.model.ZeroConfiguration();
  const LegSolution s = StandLegs(Nao().robot.model, Nao().robot.couplings, feet, &q);
  EXPECT_LE(s.level_error, 0.002);
  EXPECT_LE(s.tilt_error, 0.03);
  EXPECT_LT(s.position_error, 1e-3);
  const balance::Stance on_ground = testing::StandOnGround(Nao().robot.model, q);
  EXPECT_EQ(on_ground.support.size(), 2u);
  EXPECT_GT(on_ground.com_margin(), 0.0);
  EXPECT_TRUE(Nao().robot.couplings.Check(Nao().robot.model, q).empty());
  // The left leg out to the side and ahead, within NAO's dance stance: knees a little bent.
  EXPECT_GT(At(q, "LHipRoll"), 0.02);
  EXPECT_LT(At(q, "LHipPitch"), At(q, "RHipPitch"));
  EXPECT_GT(At(q, "LKneePitch"), 0.2);
}

TEST(StanceTest, WhatNaoCannotStandInBecomesStandingOverBothFeet) {
  // Soles that the ankles cannot keep flat (a 35 degree lean sideways, feet far out): tried
  // nearer and nearer standing straight until both lie flat.
  DancerFeet feet;
  feet.leg_length = kLeg;
  feet.left_ankle = Eigen::Vector3d(0.2, 0.3, 0);
  feet.right_ankle = Eigen::Vector3d(-0.2, -0.1, 0);
  feet.R_body_ground = Eigen::AngleAxisd(35 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  feet.floor_depth = 0.8;
  Eigen::VectorXd q = Nao().robot.model.ZeroConfiguration();
  const LegSolution s = StandLegs(Nao().robot.model, Nao().robot.couplings, feet, &q);
  EXPECT_GT(s.attempts, 1);
  EXPECT_LE(s.level_error, 0.002);
  EXPECT_LE(s.tilt_error, 0.03);
  EXPECT_EQ(testing::StandOnGround(Nao().robot.model, q).support.size(), 2u);
}

TEST(StanceTest, TheLeanIsLimitedAndTheTurnKept) {
  // Turned 40 degrees, then leaning 50 forward.
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(40 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_GB =
      turn * Eigen::AngleAxisd(50 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d limited = LimitTilt(R_GB, 10 * kDeg);
  EXPECT_NEAR(std::acos(limited.col(2).z()), 10 * kDeg, 1e-9);
  EXPECT_TRUE(limited.isUnitary(1e-9));
  // Still facing the same way on the ground.
  auto facing = [](const Eigen::Matrix3d& R) { return std::atan2(R.col(0).y(), R.col(0).x()); };
  EXPECT_NEAR(facing(limited), facing(R_GB), 1e-9);
  EXPECT_NEAR(facing(limited), 40 * kDeg, 1e-9);
  // A lean within the limit is left as it is.
  const Eigen::Matrix3d slight =
      Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(LimitTilt(slight, 10 * kDeg).isApprox(slight));
}

}  // namespace
}  // namespace odori::observe
