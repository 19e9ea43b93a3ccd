// Robots whose shapes are meshes, and robots whose meshes are missing: drawn where they are, in
// their colours, by a renderer in this process and by a worker process, each mesh sent to a
// worker once.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

#include "renders/render_process.h"
#include "renders/render_wire.h"
#include "renders/renderer.h"
#include "sim/robot/kinematics.h"
#include "sim/robot/urdf_loader.h"
#include "tests/renders/shared_renderer.h"
#include "tests/sim/robot/mesh_files.h"

namespace odori::renders {
namespace {

using robot::testing::ScratchDir;
using ::testing::HasSubstr;

constexpr int kW = 320, kH = 320;

constexpr const char* kInertia =
    R"(<inertial><mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>)";

// A red STL cube coloured by the URDF; above it a green COLLADA box (in centimetres) and at its
// left a blue OBJ cube, both in their files' own colours; on its right a link whose mesh is
// missing but whose collision box is there; above that a link with neither, drawn as a skeleton
// towards a tip.
std::string MeshBot() {
  const std::string inertia = kInertia;
  return R"(<?xml version="1.0"?>
<robot name="meshbot">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <material name="magenta"><color rgba="1 0 1 1"/></material>
  <material name="cyan"><color rgba="0 1 1 1"/></material>
  <link name="base">)" +
         inertia + R"(
    <visual><geometry><mesh filename="meshes/cube.stl" scale="0.2 0.2 0.2"/></geometry><material name="red"/></visual>
  </link>
  <link name="top">)" +
         inertia + R"(
    <visual><geometry><mesh filename="package://bot_meshes/top.dae"/></geometry></visual>
  </link>
  <link name="side">)" +
         inertia + R"(
    <visual><geometry><mesh filename="meshes/side.obj" scale="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <link name="ghost">)" +
         inertia + R"(
    <visual><geometry><mesh filename="package://absent/ghost.stl"/></geometry><material name="magenta"/></visual>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="bone">)" +
         inertia + R"(
    <visual><geometry><mesh filename="package://absent/bone.stl"/></geometry><material name="cyan"/></visual>
  </link>
  <link name="tip">)" +
         inertia + R"(</link>
  <joint name="top_joint" type="fixed"><parent link="base"/><child link="top"/><origin xyz="0 0 0.25"/></joint>
  <joint name="side_joint" type="revolute"><parent link="base"/><child link="side"/><origin xyz="0 0.2 0"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="ghost_joint" type="fixed"><parent link="base"/><child link="ghost"/><origin xyz="0 -0.25 0"/></joint>
  <joint name="bone_joint" type="fixed"><parent link="ghost"/><child link="bone"/><origin xyz="0 0 0.1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="bone"/><child link="tip"/><origin xyz="0 0 0.2"/></joint>
</robot>)";
}

// The robot's files, written once for the whole test program; the meshes are read once.
struct Files {
  ScratchDir dir{"mesh-render"};
  std::filesystem::path urdf;
  robot::LoadedRobot loaded;
  Files() : loaded(Load()) {}
  robot::LoadedRobot Load() {
    const Eigen::Vector3d lo(-0.5, -0.5, -0.5), hi(0.5, 0.5, 0.5);
    dir.Write("robot/meshes/cube.stl", robot::testing::AsciiStlBox(lo, hi));
    dir.Write("robot/meshes/side.mtl", robot::testing::Mtl("blue", {0.1, 0.2, 0.9}));
    dir.Write("robot/meshes/side.obj", robot::testing::ObjBox(lo, hi, "side.mtl", "blue"));
    dir.Write("pkgs/bot_meshes/top.dae",
              robot::testing::DaeBox({-5, -5, 0}, {5, 5, 10}, 0.01, "Z_UP", {0.1, 0.8, 0.2}));
    urdf = dir.Write("robot/meshbot.urdf", MeshBot());
    robot::UrdfOptions options;
    options.mesh_paths = {dir.path() / "pkgs"};
    options.ros_package_path = false;
    auto r = robot::LoadUrdfFile(urdf, options);
    EXPECT_TRUE(r.ok()) << r.error().ToString();
    return std::move(*r);
  }
};

const Files& Bot() {
  static const Files files;
  return files;
}
const robot::RobotModel& Model() { return Bot().loaded.model; }

using testing::SharedRenderer;

RenderSettings Plain() {
  RenderSettings s;
  s.width = kW;
  s.height = kH;
  s.floor = false;
  return s;
}

struct Shot {
  Scene scene;
  Camera camera;
  Image image;
};

Shot Take(const SceneOptions& options = {}, SceneRenderer* renderer = nullptr) {
  Shot shot;
  auto scene = BuildScene(Model(), Model().ZeroConfiguration(), options);
  EXPECT_TRUE(scene.ok()) << scene.error().ToString();
  shot.scene = *scene;
  shot.camera = PresetCamera(View::kFront, shot.scene.bounds, 1.0);
  auto image = (renderer ? *renderer : SharedRenderer()).Render(shot.scene, shot.camera, Plain());
  EXPECT_TRUE(image.ok()) << image.error().ToString();
  shot.image = *image;
  return shot;
}

// Where a point fixed in a link is in the scene, and the colour drawn there.
Eigen::Vector3d InScene(const Shot& shot, const char* link, const Eigen::Vector3d& p_L) {
  robot::KinematicsData data(Model());
  robot::ForwardKinematics(Model(), Model().ZeroConfiguration(), &data, shot.scene.X_WRoot);
  return robot::LinkPose(Model(), data, link) * p_L;
}

Eigen::Vector2d Pixel(const Shot& shot, const Eigen::Vector3d& p_W) {
  return ProjectToPixel(shot.camera, kW, kH, shot.scene.bounds, p_W);
}

Eigen::Vector3i ColourAt(const Shot& shot, const Eigen::Vector2d& px) {
  const std::uint8_t* p = shot.image.pixel(static_cast<int>(px.x()), static_cast<int>(px.y()));
  return {p[0], p[1], p[2]};
}
Eigen::Vector3i ColourAt(const Shot& shot, const char* link, const Eigen::Vector3d& p_L) {
  return ColourAt(shot, Pixel(shot, InScene(shot, link, p_L)));
}

bool IsBackground(const Eigen::Vector3i& c) {
  return (c - Eigen::Vector3i(242, 242, 245)).cwiseAbs().sum() <= 24;
}

// The channel that stands out: 0 red, 1 green, 2 blue, by at least `margin`.
bool Dominant(const Eigen::Vector3i& c, int channel, int margin = 50) {
  for (int k = 0; k < 3; ++k)
    if (k != channel && c[channel] < c[k] + margin) return false;
  return true;
}

TEST(MeshSceneTest, MeshesAreInTheSceneWithTheirScaleAndTheRobotStandsOnTheFloor) {
  const robot::RobotModel& bot = Model();
  EXPECT_EQ(Bot().loaded.meshes.files, 5);
  EXPECT_EQ(Bot().loaded.meshes.not_found, 2);
  auto scene = BuildScene(bot, bot.ZeroConfiguration());
  ASSERT_TRUE(scene.ok()) << scene.error().ToString();
  int meshes = 0;
  for (const DrawItem& item : scene->items) meshes += item.kind == robot::Shape::Kind::kMesh;
  EXPECT_EQ(meshes, 3);
  // The 0.2 m cube is the lowest thing: its bottom on the floor, its centre 0.1 m up. The top of
  // the 10 cm COLLADA box, 0.25 m above the cube's centre, is the highest.
  EXPECT_NEAR(scene->bounds.min().z(), 0.0, 1e-6);
  EXPECT_NEAR(scene->X_WRoot.translation().z(), 0.1, 1e-6);
  EXPECT_NEAR(scene->bounds.max().z(), 0.1 + 0.25 + 0.1, 1e-6);
  EXPECT_NEAR(scene->bounds.max().y(), 0.25, 1e-6) << "the OBJ cube's far side";
}

TEST(MeshRenderTest, MeshesAreDrawnWhereTheyAreInTheirColours) {
  const Shot shot = Take();
  // The URDF's red on the STL cube; the COLLADA box's own green; the OBJ's own blue.
  EXPECT_TRUE(Dominant(ColourAt(shot, "base", {0.1, 0, 0}), 0))
      << ColourAt(shot, "base", {0.1, 0, 0}).transpose();
  EXPECT_TRUE(Dominant(ColourAt(shot, "top", {0.05, 0, 0.05}), 1, 40))
      << ColourAt(shot, "top", {0.05, 0, 0.05}).transpose();
  EXPECT_TRUE(Dominant(ColourAt(shot, "side", {0.05, 0, 0}), 2, 40))
      << ColourAt(shot, "side", {0.05, 0, 0}).transpose();
  // Each mesh ends where its scaled size says: just outside is background, just inside is not.
  EXPECT_TRUE(IsBackground(ColourAt(shot, "top", {0.05, 0, 0.115})));
  EXPECT_FALSE(IsBackground(ColourAt(shot, "top", {0.05, 0, 0.085})));
  EXPECT_TRUE(IsBackground(ColourAt(shot, "side", {0.05, 0.065, 0})));
  EXPECT_FALSE(IsBackground(ColourAt(shot, "side", {0.05, 0.035, 0})));
  EXPECT_TRUE(IsBackground(ColourAt(shot, "base", {0.1, 0, 0.17}))) << "between cube and box";
}

TEST(MeshRenderTest, MissingMeshesAreDrawnFromCollisionsThenAsASkeleton) {
  const Shot shot = Take();
  // The ghost's collision box, in its visual's magenta.
  const Eigen::Vector3i ghost = ColourAt(shot, "ghost", {0.05, 0, 0});
  EXPECT_GT(ghost.x(), ghost.y() + 50) << ghost.transpose();
  EXPECT_GT(ghost.z(), ghost.y() + 50) << ghost.transpose();
  EXPECT_TRUE(IsBackground(ColourAt(shot, "ghost", {0.05, -0.065, 0})));
  EXPECT_FALSE(IsBackground(ColourAt(shot, "ghost", {0.05, -0.035, 0})));
  // The bone: a cyan capsule from its frame to the tip's joint, thin beside it.
  for (double z : {0.05, 0.1, 0.15}) {
    const Eigen::Vector3i bone = ColourAt(shot, "bone", {0.0, 0, z});
    EXPECT_GT(bone.y(), bone.x() + 50) << z << ": " << bone.transpose();
    EXPECT_GT(bone.z(), bone.x() + 50) << z << ": " << bone.transpose();
  }
  EXPECT_TRUE(IsBackground(ColourAt(shot, "bone", {0.0, 0.05, 0.1}))) << "beside the capsule";
  // The tip has no visual of its own: nothing beyond the bone's end sphere.
  EXPECT_TRUE(IsBackground(ColourAt(shot, "tip", {0.0, 0, 0.05})));
}

TEST(MeshRenderTest, AHighlightedMeshIsTinted) {
  SceneOptions options;
  options.highlight_joints = {"side_joint"};
  const Shot shot = Take(options);
  // Beside the joint's marker, which is drawn over the face's centre.
  const Eigen::Vector3i side = ColourAt(shot, "side", {0.05, 0.03, 0.03});
  EXPECT_GT(side.x(), 180) << side.transpose();
  EXPECT_GT(side.y(), 150) << side.transpose();
  EXPECT_LT(side.z(), side.y() - 80) << "yellow, not the OBJ's blue: " << side.transpose();
  const Eigen::Vector3i marker = ColourAt(shot, "side", {0.05, 0, 0});
  EXPECT_GT(marker.x(), marker.y() + 60) << "the joint's orange marker: " << marker.transpose();
  // The others keep their colours.
  EXPECT_TRUE(Dominant(ColourAt(shot, "top", {0.05, 0, 0.05}), 1, 40));
}

TEST(MeshRenderTest, MeshesCastShadowsOnTheFloor) {
  auto scene = BuildScene(Model(), Model().ZeroConfiguration());
  ASSERT_TRUE(scene.ok());
  const Camera camera = PresetCamera(View::kThreeQuarter, scene->bounds, 1.0);
  RenderSettings with = Plain(), without = Plain();
  with.floor = without.floor = true;
  without.shadow = false;
  auto a = SharedRenderer().Render(*scene, camera, with);
  auto b = SharedRenderer().Render(*scene, camera, without);
  ASSERT_TRUE(a.ok() && b.ok());
  int darker = 0;
  for (std::size_t i = 0; i < a->rgb.size(); i += 3) darker += a->rgb[i] + 20 < b->rgb[i];
  EXPECT_GT(darker, 200);
}

TEST(MeshWireTest, EachMeshTravelsOncePerWorker) {
  auto scene = BuildScene(Model(), Model().ZeroConfiguration());
  ASSERT_TRUE(scene.ok());
  std::size_t mesh_bytes = 0;
  for (const robot::Link& link : Model().links())
    for (const robot::Shape& s : link.drawn)
      if (s.mesh) mesh_bytes += s.mesh->byte_size();
  SentMeshes sent;
  ReceivedMeshes held;
  const auto first = EncodeRenderRequest(*scene, {}, Plain(), &sent);
  const auto second = EncodeRenderRequest(*scene, {}, Plain(), &sent);
  EXPECT_EQ(sent.count(), 3u);
  EXPECT_GE(first.size(), second.size() + mesh_bytes);
  auto a = DecodeRenderRequest(first, &held);
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_EQ(held.count(), 3u);
  auto b = DecodeRenderRequest(second, &held);
  ASSERT_TRUE(b.ok()) << b.error().ToString();
  ASSERT_EQ(b->scene.items.size(), scene->items.size());
  for (std::size_t i = 0; i < scene->items.size(); ++i) {
    const DrawItem& sent_item = scene->items[i];
    const DrawItem& got = b->scene.items[i];
    EXPECT_EQ(got.kind, sent_item.kind);
    EXPECT_EQ(got.mesh_colors, sent_item.mesh_colors);
    if (!sent_item.mesh) continue;
    ASSERT_TRUE(got.mesh);
    EXPECT_EQ(got.mesh->id, sent_item.mesh->id);
    EXPECT_EQ(got.mesh->vertices, sent_item.mesh->vertices);
    EXPECT_EQ(got.mesh->indices, sent_item.mesh->indices);
  }
  // A worker that does not hold the meshes refuses the second request, and holds nothing new.
  ReceivedMeshes fresh;
  auto refused = DecodeRenderRequest(second, &fresh);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.error().message, HasSubstr("neither brings nor the worker holds"));
  EXPECT_EQ(fresh.count(), 0u);
  // Once cleared (a new worker), everything travels again and the worker drops what it had.
  sent.Clear();
  const auto third = EncodeRenderRequest(*scene, {}, Plain(), &sent);
  EXPECT_EQ(third.size(), first.size());
}

TEST(MeshWireTest, PastTheBudgetMeshesNotDrawnAreDropped) {
  auto scene = BuildScene(Model(), Model().ZeroConfiguration());
  ASSERT_TRUE(scene.ok());
  // A scene of the cube alone, then one of the others: with room for one mesh, the cube goes.
  Scene cube = *scene, others = *scene;
  std::erase_if(cube.items, [](const DrawItem& i) {
    return !i.mesh || i.mesh->source.find("cube.stl") == std::string::npos;
  });
  std::erase_if(others.items, [](const DrawItem& i) {
    return !i.mesh || i.mesh->source.find("cube.stl") != std::string::npos;
  });
  ASSERT_EQ(cube.items.size(), 1u);
  SentMeshes sent(1);
  ReceivedMeshes held;
  ASSERT_TRUE(DecodeRenderRequest(EncodeRenderRequest(cube, {}, Plain(), &sent), &held).ok());
  EXPECT_TRUE(held.holds(cube.items[0].mesh->id));
  ASSERT_TRUE(DecodeRenderRequest(EncodeRenderRequest(others, {}, Plain(), &sent), &held).ok());
  EXPECT_FALSE(sent.holds(cube.items[0].mesh->id));
  EXPECT_FALSE(held.holds(cube.items[0].mesh->id)) << "the worker was told to drop it";
  EXPECT_EQ(held.count(), 2u) << "a scene's own meshes stay, over the budget or not";
}

TEST(MeshWireTest, TruncatedRequestsWithMeshesAreRefused) {
  auto scene = BuildScene(Model(), Model().ZeroConfiguration());
  ASSERT_TRUE(scene.ok());
  std::vector<std::uint8_t> bytes = EncodeRenderRequest(*scene, {}, Plain());
  for (std::size_t cut : {bytes.size() / 4, bytes.size() / 2, bytes.size() - 1})
    EXPECT_FALSE(DecodeRenderRequest(std::span(bytes).first(cut)).ok()) << cut;
}

TEST(MeshWorkerTest, AWorkerDrawsTheSamePixelsAndKeepsTheMeshes) {
  auto process = RenderProcess::Start({});
  ASSERT_TRUE(process.ok()) << process.error().ToString();
  const Shot here = Take();
  const Shot there = Take({}, process->get());
  EXPECT_TRUE(there.image.rgb == here.image.rgb) << "the worker's picture differs";
  EXPECT_EQ((*process)->sent_meshes().count(), 3u);
  // Drawn again from the meshes the worker holds.
  const Shot again = Take({}, process->get());
  EXPECT_TRUE(again.image.rgb == here.image.rgb);
  // A worker that dies is replaced, and the next picture sends the meshes again.
  ::kill((*process)->pid(), SIGKILL);
  EXPECT_FALSE((*process)->Render(here.scene, here.camera, Plain()).ok());
  EXPECT_EQ((*process)->sent_meshes().count(), 0u);
  const Shot replaced = Take({}, process->get());
  EXPECT_TRUE(replaced.image.rgb == here.image.rgb);
}

}  // namespace
}  // namespace odori::renders
