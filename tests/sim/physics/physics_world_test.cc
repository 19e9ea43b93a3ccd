#include "sim/physics/physics_world.h"

#include <gtest/gtest.h>

#include "sim/balance/support.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::physics {
namespace {

using robot::testing::Nao;

struct Standing {
  std::unique_ptr<PhysicsWorld> world;
  balance::Stance stance;
};

// The zero pose with every joint moved into its range (NAO's elbow rolls stop short of 0).
Eigen::VectorXd StandingPose() {
  const robot::RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  for (int i = 0; i < nao.num_positions(); ++i) {
    const robot::Joint& j = nao.joints()[nao.position_joints()[i]];
    q[i] = std::clamp(q[i], j.lower, j.upper);
  }
  return q;
}

Standing StandAt(const Eigen::VectorXd& q, const PhysicsSettings& settings = {}) {
  const robot::RobotModel& nao = Nao();
  auto feet = balance::FindFeet(nao);
  robot::KinematicsData data(nao);
  Standing s;
  s.stance = balance::PlaceOnGround(nao, *feet, q, &data);
  auto world = PhysicsWorld::Create(nao, settings, q, s.stance.X_WR);
  EXPECT_TRUE(world.ok()) << world.error().ToString();
  s.world = std::move(*world);
  return s;
}

TEST(PhysicsWorldTest, ZeroPoseStandsStillAndFeetCarryTheWeight) {
  const robot::RobotModel& nao = Nao();
  Standing s = StandAt(StandingPose());
  RobotState start, state;
  s.world->ReadState(&start);
  EXPECT_NEAR((start.p_WCom - s.stance.p_WCom).norm(), 0.0, 1e-3);
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(s.world->Step());
  s.world->ReadState(&state);
  EXPECT_NEAR(state.X_WR.translation().z(), start.X_WR.translation().z(), 0.005);
  double weight = 0;
  for (const GroundContact& c : s.world->contacts()) weight += c.normal_force;
  EXPECT_NEAR(weight, nao.total_mass() * 9.81, 0.05 * nao.total_mass() * 9.81);
  EXPECT_LT((state.q - start.q).cwiseAbs().maxCoeff(), 0.01);
}

}  // namespace
}  // namespace odori::physics
