#include "sim/physics/physics_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/balance/support.h"
#include "sim/robot/urdf_loader.h"
#include "tests/sim/robot/mesh_files.h"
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

// A block whose only collision shape is a mesh (a unit cube scaled to 0.3 x 0.2 x 0.1 m), on a
// hinge carrying a small weight, dropped from 5 cm above the ground; with `mesh_found` false the
// mesh file is absent.
struct MeshBlock {
  std::unique_ptr<robot::LoadedRobot> robot;  // where the world's model stays put
  std::unique_ptr<PhysicsWorld> world;
  std::string error;
};

MeshBlock DropMeshBlock(bool mesh_found) {
  robot::testing::ScratchDir dir("physics-mesh");
  if (mesh_found)
    dir.Write("block.stl", robot::testing::BinaryStlBox({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
  const auto urdf = dir.Write("block.urdf", R"(<?xml version="1.0"?>
<robot name="block">
  <link name="block">
    <inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <collision><geometry><mesh filename="block.stl" scale="0.3 0.2 0.1"/></geometry></collision>
  </link>
  <link name="weight">
    <inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="hinge" type="revolute"><parent link="block"/><child link="weight"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>)");
  robot::UrdfOptions options;
  options.ros_package_path = false;
  auto loaded = robot::LoadUrdfFile(urdf, options);
  EXPECT_TRUE(loaded.ok()) << loaded.error().ToString();
  MeshBlock block;
  block.robot = std::make_unique<robot::LoadedRobot>(std::move(*loaded));
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  X_WR.translation().z() = 0.05 + 0.05;
  const robot::RobotModel& model = block.robot->model;
  auto world = PhysicsWorld::Create(model, PhysicsSettings{}, model.ZeroConfiguration(), X_WR);
  if (world.ok()) {
    block.world = std::move(*world);
  } else {
    block.error = world.error().ToString();
  }
  return block;
}

TEST(PhysicsWorldTest, AMeshCollidesAsItsConvexHullAndRestsOnTheGround) {
  MeshBlock block = DropMeshBlock(true);
  ASSERT_TRUE(block.world) << block.error;
  PhysicsWorld* world = block.world.get();
  for (int i = 0; i < 1500; ++i) ASSERT_TRUE(world->Step());
  RobotState state;
  world->ReadState(&state);
  // The block's half height, 5 cm, over the ground (Bullet keeps a 1 mm margin round a hull).
  EXPECT_NEAR(state.X_WR.translation().z(), 0.05, 0.002);
  EXPECT_LT(std::abs(state.X_WR.linear()(2, 2) - 1.0), 1e-3) << "it lies flat";
  double weight = 0.0;
  for (const GroundContact& c : world->contacts()) weight += c.normal_force;
  EXPECT_NEAR(weight, 2.1 * 9.81, 0.05 * 2.1 * 9.81);
}

TEST(PhysicsWorldTest, ARobotWhoseCollisionMeshesAreMissingHasNothingToCollide) {
  // As before meshes collided: the shape is left out, and a robot left without any is refused.
  MeshBlock block = DropMeshBlock(false);
  EXPECT_FALSE(block.world);
  EXPECT_THAT(block.error, ::testing::HasSubstr("has no collision shapes to simulate"));
  EXPECT_EQ(block.robot->meshes.not_found, 1);
  EXPECT_TRUE(block.robot->model.links()[0].collisions.empty());
}

}  // namespace
}  // namespace odori::physics
