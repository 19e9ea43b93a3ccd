// URDFs whose shapes are meshes: where the files are found, how they are shared, and what is
// drawn for the links whose meshes are missing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>

#include "sim/robot/mesh_paths.h"
#include "sim/robot/urdf_loader.h"
#include "tests/sim/robot/mesh_files.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::robot {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ScratchDir;

const Eigen::Vector3d kLo(-0.5, -0.5, -0.5), kHi(0.5, 0.5, 0.5);

// Sets an environment variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::optional<std::string>& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value->c_str(), 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

constexpr const char* kInertia =
    R"(<inertial><mass value="MASS"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>)";

std::string Inertia(double mass) {
  std::string s = kInertia;
  s.replace(s.find("MASS"), 4, std::to_string(mass));
  return s;
}

// An arm whose four visuals name their meshes four ways: relative, package:// (found through
// ROS_PACKAGE_PATH), package:// (found through mesh_paths) and file://; `twin` shares the base's.
std::string ArmUrdf(const std::filesystem::path& hand_dae) {
  return R"(<?xml version="1.0"?>
<robot name="arm">
  <material name="steel"><color rgba="0.2 0.3 0.9 1"/></material>
  <link name="base">)" +
         Inertia(1.0) + R"(
    <visual><geometry><mesh filename="meshes/base.stl" scale="0.2 0.2 0.1"/></geometry></visual>
  </link>
  <link name="twin">)" +
         Inertia(0.1) + R"(
    <visual><origin xyz="0.3 0 0"/><geometry><mesh filename="meshes/base.stl" scale="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <link name="upper">)" +
         Inertia(0.5) + R"(
    <visual><geometry><mesh filename="package://arm_meshes/meshes/upper.stl" scale="0.05 0.05 0.3"/></geometry>
      <material name="steel"/></visual>
    <collision><origin xyz="0 0 0.15"/><geometry><box size="0.05 0.05 0.3"/></geometry></collision>
  </link>
  <link name="tool">)" +
         Inertia(0.2) + R"(
    <visual><geometry><mesh filename="package://tool_meshes/meshes/tool.obj" scale="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <link name="hand">)" +
         Inertia(0.1) + R"(
    <visual><geometry><mesh filename="file://)" +
         hand_dae.string() + R"("/></geometry></visual>
  </link>
  <joint name="twin_joint" type="fixed"><parent link="base"/><child link="twin"/></joint>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="tool"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="fixed"><parent link="tool"/><child link="hand"/><origin xyz="0 0 0.1"/></joint>
</robot>)";
}

// The arm's files: the URDF in robot/, its relative mesh beside it, one package under pkgs/,
// another under extra/, and the hand's DAE somewhere else.
struct ArmFiles {
  ScratchDir dir{"urdf-meshes"};
  std::filesystem::path urdf, pkgs, extra;
  ArmFiles() {
    dir.Write("robot/meshes/base.stl", testing::AsciiStlBox(kLo, kHi));
    dir.Write("pkgs/arm_meshes/meshes/upper.stl",
              testing::BinaryStlBox({-0.5, -0.5, 0.0}, {0.5, 0.5, 1.0}));
    dir.Write("extra/tool_meshes/meshes/tool.mtl", testing::Mtl("green", {0.1, 0.8, 0.2}));
    dir.Write("extra/tool_meshes/meshes/tool.obj", testing::ObjBox(kLo, kHi, "tool.mtl", "green"));
    const auto hand = dir.Write("elsewhere/hand.dae", testing::DaeBox({-2, -2, 0}, {2, 2, 4}, 0.01,
                                                                      "Z_UP", {0.9, 0.1, 0.1}));
    urdf = dir.Write("robot/arm.urdf", ArmUrdf(hand));
    pkgs = dir.path() / "pkgs";
    extra = dir.path() / "extra";
  }
};

const Link& LinkOf(const RobotModel& model, const char* name) {
  return model.links()[*model.FindLink(name)];
}

TEST(MeshPathsTest, CandidatesFollowTheRosConvention) {
  const std::filesystem::path urdf_dir = "/r/urdf";
  const std::vector<std::filesystem::path> roots = {"/ws/src", "/opt/nao_meshes/"};
  EXPECT_EQ(MeshCandidates("package://nao_meshes/meshes/a.dae", urdf_dir, roots),
            (std::vector<std::filesystem::path>{
                "/ws/src/nao_meshes/meshes/a.dae", "/opt/nao_meshes/meshes/a.dae",
                "/opt/nao_meshes/nao_meshes/meshes/a.dae", "/r/urdf/meshes/a.dae"}));
  EXPECT_EQ(MeshCandidates("meshes/a.stl", urdf_dir, roots),
            std::vector<std::filesystem::path>{"/r/urdf/meshes/a.stl"});
  // A stored space's URDF has forgotten its folder: relative meshes in the --mesh-path folders.
  EXPECT_EQ(MeshCandidates("meshes/a.stl", ".", roots, {"/bot"}),
            (std::vector<std::filesystem::path>{"./meshes/a.stl", "/bot/meshes/a.stl"}));
  EXPECT_EQ(MeshCandidates("/m/a.stl", urdf_dir, roots, {"/bot"}),
            std::vector<std::filesystem::path>{"/m/a.stl"});
  EXPECT_EQ(MeshCandidates("file:///m/a.stl", urdf_dir, roots),
            std::vector<std::filesystem::path>{"/m/a.stl"});
  EXPECT_EQ(MeshCandidates("file://m/a.stl", urdf_dir, roots),
            std::vector<std::filesystem::path>{"/r/urdf/m/a.stl"});
  EXPECT_TRUE(MeshCandidates("package://nao_meshes", urdf_dir, roots).empty());
  EXPECT_TRUE(MeshCandidates("http://example.com/a.stl", urdf_dir, roots).empty());
  EXPECT_EQ(PackageOf("package://nao_meshes/meshes/a.dae"), "nao_meshes");
  EXPECT_FALSE(PackageOf("meshes/a.dae"));
}

TEST(MeshPathsTest, RosPackagePathIsSplitOnColons) {
  {
    ScopedEnv env("ROS_PACKAGE_PATH", "/a/b::/c/");
    EXPECT_EQ(RosPackagePath(), (std::vector<std::filesystem::path>{"/a/b", "/c/"}));
  }
  ScopedEnv unset("ROS_PACKAGE_PATH", std::nullopt);
  EXPECT_TRUE(RosPackagePath().empty());
}

TEST(UrdfMeshesTest, MeshesAreFoundRelativeThroughPackagesAndByFileUrl) {
  ArmFiles files;
  ScopedEnv env("ROS_PACKAGE_PATH", files.pkgs.string());
  UrdfOptions options;
  options.mesh_paths = {files.extra};
  MeshLibrary library;
  options.meshes = &library;
  auto loaded = LoadUrdfFile(files.urdf, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_TRUE(loaded->warnings.empty()) << loaded->warnings[0];
  EXPECT_EQ(loaded->meshes.files, 4);
  EXPECT_EQ(loaded->meshes.not_found, 0);
  EXPECT_TRUE(loaded->meshes.summary.empty());
  EXPECT_EQ(loaded->meshes.triangles, 4u * 12u);
  const RobotModel& arm = loaded->model;
  for (const char* name : {"base", "twin", "upper", "tool", "hand"}) {
    const Link& link = LinkOf(arm, name);
    ASSERT_EQ(link.visuals.size(), 1u) << name;
    EXPECT_EQ(link.visuals[0].kind, Shape::Kind::kMesh) << name;
    ASSERT_TRUE(link.visuals[0].mesh) << name;
    EXPECT_EQ(link.appearance, Appearance::kVisuals) << name;
    EXPECT_EQ(link.drawn.size(), 1u) << name;
  }
  EXPECT_EQ(LinkOf(arm, "upper").visuals[0].mesh_path,
            (files.pkgs / "arm_meshes/meshes/upper.stl").string());
  EXPECT_EQ(LinkOf(arm, "tool").visuals[0].mesh_path,
            (files.extra / "tool_meshes/meshes/tool.obj").string());
  EXPECT_EQ(LinkOf(arm, "base").visuals[0].size, Eigen::Vector3d(0.2, 0.2, 0.1)) << "the scale";
  EXPECT_EQ(LinkOf(arm, "upper").visuals[0].material, "steel");
  EXPECT_TRUE(LinkOf(arm, "tool").visuals[0].material.empty()) << "no URDF material";
  // One file used by two links is one mesh, read once.
  EXPECT_EQ(LinkOf(arm, "base").visuals[0].mesh.get(), LinkOf(arm, "twin").visuals[0].mesh.get());
  EXPECT_EQ(library.reads(), 4u);
  // A second model of the same files shares them too.
  auto again = LoadUrdfFile(files.urdf, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(LinkOf(again->model, "hand").visuals[0].mesh.get(),
            LinkOf(arm, "hand").visuals[0].mesh.get());
  EXPECT_EQ(library.reads(), 4u);
}

TEST(UrdfMeshesTest, APackageRootMayBeThePackageItself) {
  ArmFiles files;
  ScopedEnv env("ROS_PACKAGE_PATH", (files.pkgs / "arm_meshes").string() + ":" +
                                        (files.extra / "tool_meshes").string());
  auto loaded = LoadUrdfFile(files.urdf);
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_EQ(loaded->meshes.not_found, 0) << loaded->meshes.summary;
  // Without ROS_PACKAGE_PATH in the options, the same files are missing.
  UrdfOptions no_env;
  no_env.ros_package_path = false;
  auto without = LoadUrdfFile(files.urdf, no_env);
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(without->meshes.not_found, 2);
}

TEST(UrdfMeshesTest, MissingMeshesAreOneLineAndLinksGetStandIns) {
  ArmFiles files;
  ScopedEnv env("ROS_PACKAGE_PATH", std::nullopt);
  auto loaded = LoadUrdfFile(files.urdf);
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  const MeshReport& report = loaded->meshes;
  EXPECT_EQ(report.files, 4);
  EXPECT_EQ(report.not_found, 2);
  EXPECT_EQ(report.links_from_collisions, 1);
  EXPECT_EQ(report.links_as_skeleton, 1);
  EXPECT_EQ(report.missing_packages, (std::set<std::string>{"arm_meshes", "tool_meshes"}));
  ASSERT_EQ(loaded->warnings.size(), 1u) << "one line, not one a mesh";
  EXPECT_EQ(loaded->warnings[0], report.summary);
  EXPECT_THAT(report.summary, HasSubstr("2 of 4 mesh files not found"));
  EXPECT_THAT(report.summary, HasSubstr("package://arm_meshes/meshes/upper.stl"));
  EXPECT_THAT(report.summary,
              HasSubstr("searched: the URDF's folder " + files.urdf.parent_path().string()));
  EXPECT_THAT(report.summary,
              HasSubstr("drawing collision shapes for 1 links and a skeleton for 1"));
  EXPECT_THAT(report.summary, Not(HasSubstr("physics")));

  const RobotModel& arm = loaded->model;
  // The upper arm's visual is missing: its collision box stands in, in the visual's colour.
  const Link& upper = LinkOf(arm, "upper");
  EXPECT_TRUE(upper.visuals.empty());
  EXPECT_EQ(upper.missing_visual_meshes, 1);
  EXPECT_EQ(upper.appearance, Appearance::kCollisions);
  ASSERT_EQ(upper.drawn.size(), 1u);
  EXPECT_EQ(upper.drawn[0].kind, Shape::Kind::kBox);
  EXPECT_EQ(upper.drawn[0].material, "steel");
  EXPECT_TRUE(upper.drawn[0].rgba.isApprox(Eigen::Vector4d(0.2, 0.3, 0.9, 1.0), 1e-6));
  // The tool has no collision shape: a skeleton, a capsule to the wrist (a child with mass).
  const Link& tool = LinkOf(arm, "tool");
  EXPECT_EQ(tool.appearance, Appearance::kSkeleton);
  ASSERT_FALSE(tool.drawn.empty());
  EXPECT_EQ(tool.drawn[0].kind, Shape::Kind::kCylinder);
  EXPECT_NEAR(tool.drawn[0].size.y(), 0.1, 1e-12) << "as long as the way to the wrist";
  EXPECT_TRUE(tool.drawn[0].X_LS.translation().isApprox(Eigen::Vector3d(0, 0, 0.05)));
  // The others are as they were.
  EXPECT_EQ(LinkOf(arm, "base").appearance, Appearance::kVisuals);
  EXPECT_EQ(LinkOf(arm, "hand").appearance, Appearance::kVisuals);
}

TEST(UrdfMeshesTest, AnUnreadableMeshIsCountedAndNamed) {
  ArmFiles files;
  ScopedEnv env("ROS_PACKAGE_PATH", files.pkgs.string());
  files.dir.Write("pkgs/arm_meshes/meshes/upper.stl", "solid x\nnot a mesh\n");
  UrdfOptions options;
  options.mesh_paths = {files.extra};
  auto loaded = LoadUrdfFile(files.urdf, options);
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_EQ(loaded->meshes.not_found, 0);
  EXPECT_EQ(loaded->meshes.unreadable, 1);
  EXPECT_THAT(loaded->meshes.summary, HasSubstr("1 of 4 mesh files could not be read"));
  EXPECT_THAT(loaded->meshes.summary, HasSubstr("upper.stl"));
  EXPECT_EQ(LinkOf(loaded->model, "upper").appearance, Appearance::kCollisions);
}

TEST(UrdfMeshesTest, AMeshScaleOfZeroIsAnError) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="flat">
  <link name="a"><visual><geometry><mesh filename="a.stl" scale="1 0 1"/></geometry></visual></link>
</robot>)";
  auto loaded = LoadUrdfString(urdf, "flat.urdf", "/nonexistent");
  ASSERT_FALSE(loaded.ok());
  EXPECT_THAT(loaded.error().ToString(), HasSubstr("flat.urdf"));
  EXPECT_THAT(loaded.error().ToString(), HasSubstr("link 'a': mesh 'a.stl' has a scale"));
}

TEST(UrdfMeshesTest, SkeletonsAreSizedForTheRobotAndEndInSpheres) {
  // A 1 m chain whose every mesh is missing and that has no collision shapes.
  const std::string urdf =
      R"(<?xml version="1.0"?>
<robot name="chain">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="a">)" +
      Inertia(1.0) +
      R"(<visual><geometry><mesh filename="a.stl"/></geometry><material name="red"/></visual></link>
  <link name="b">)" +
      Inertia(1.0) + R"(<visual><geometry><mesh filename="b.stl"/></geometry></visual></link>
  <link name="frame"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 1"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="frame"/><origin xyz="0 0.5 0"/></joint>
</robot>)";
  auto loaded = LoadUrdfString(urdf, "chain.urdf", "/nonexistent");
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_EQ(loaded->meshes.links_as_skeleton, 2);
  const RobotModel& chain = loaded->model;
  // a: a capsule (rod and end sphere) to b's joint, 3 % of the robot's 1 m, and its hub sphere.
  const Link& a = LinkOf(chain, "a");
  ASSERT_EQ(a.drawn.size(), 3u);
  EXPECT_EQ(a.drawn[0].kind, Shape::Kind::kCylinder);
  EXPECT_NEAR(a.drawn[0].size.x(), 0.03, 1e-12);
  EXPECT_NEAR(a.drawn[0].size.y(), 1.0, 1e-12);
  EXPECT_EQ(a.drawn[1].kind, Shape::Kind::kSphere);
  EXPECT_TRUE(a.drawn[1].X_LS.translation().isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_EQ(a.drawn[0].material, "red") << "in the link's colour";
  // b: the massless frame beyond it gets no capsule; b is a leaf and ends in a sphere.
  const Link& b = LinkOf(chain, "b");
  ASSERT_EQ(b.drawn.size(), 1u);
  EXPECT_EQ(b.drawn[0].kind, Shape::Kind::kSphere);
  EXPECT_GT(b.drawn[0].size.x(), 0.03);
  EXPECT_EQ(LinkOf(chain, "frame").appearance, Appearance::kNone);
}

TEST(UrdfMeshesTest, ARobotWithoutVisualsIsDrawnFromWhatItHas) {
  const std::string urdf =
      R"(<?xml version="1.0"?>
<robot name="bare">
  <link name="a">)" +
      Inertia(1.0) + R"(<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="b">)" +
      Inertia(1.0) + R"(</link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
  auto loaded = LoadUrdfString(urdf, "bare.urdf", "/nonexistent");
  ASSERT_TRUE(loaded.ok()) << loaded.error().ToString();
  EXPECT_EQ(LinkOf(loaded->model, "a").appearance, Appearance::kCollisions);
  EXPECT_EQ(LinkOf(loaded->model, "b").appearance, Appearance::kSkeleton);
  EXPECT_TRUE(loaded->warnings.empty()) << "nothing is missing";
}

TEST(UrdfMeshesTest, OdorisNaoIsDrawnFromItsVisualsAlone) {
  const RobotModel& nao = testing::Nao();
  for (const Link& link : nao.links()) {
    EXPECT_EQ(link.appearance, link.visuals.empty() ? Appearance::kNone : Appearance::kVisuals)
        << link.name;
    EXPECT_EQ(link.drawn.size(), link.visuals.size()) << link.name;
  }
  auto loaded = LoadUrdfFile(testing::NaoUrdfPath());
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->meshes.files, 0);
  EXPECT_TRUE(loaded->meshes.summary.empty());
}

}  // namespace
}  // namespace odori::robot
