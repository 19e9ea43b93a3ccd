#include "sim/physics/physics_world.h"

#include <gtest/gtest.h>

#include "sim/balance/support.h"
#include "tests/sim/test_poses.h"

namespace odori::physics {
namespace {

using sim::testing::Nao;

struct Standing {
  std::unique_ptr<PhysicsWorld> world;
  balance::Stance stance;
};

Standing StandAt(const Eigen::VectorXd& q, const PhysicsSettings& settings = {}) {
  const robot::RobotModel& nao = Nao();
  robot::KinematicsData data(nao);
  Standing s;
  s.stance = balance::PlaceOnGround(nao, sim::testing::Feet(), q, &data);
  auto world = PhysicsWorld::Create(nao, settings, q, s.stance.X_WR);
  EXPECT_TRUE(world.ok()) << world.error().ToString();
  s.world = std::move(*world);
  return s;
}

TEST(PhysicsWorldTest, ZeroPoseStandsStillAndFeetCarryTheWeight) {
  const robot::RobotModel& nao = Nao();
  Standing s = StandAt(sim::testing::Standing());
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
