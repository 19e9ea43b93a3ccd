#include "server/service/loaded_spaces.h"

#include <gtest/gtest.h>

#include "renders/render_service.h"
#include "server/space/sqlite_store.h"
#include "server/store/sqlite_database.h"
#include "tests/sim/robot/mesh_files.h"

namespace odori::service {
namespace {

using robot::testing::AsciiStlBox;
using robot::testing::ScratchDir;

// A one-joint robot whose link is a mesh in the package `bot_meshes`, stored as a space.
class LoadedSpacesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("pkgs/bot_meshes/box.stl",
               AsciiStlBox(Eigen::Vector3d(-0.05, -0.05, 0), Eigen::Vector3d(0.05, 0.05, 0.1)));
    space::SpaceDefinition def;
    def.name = "meshbot";
    def.robot.name = "meshbot";
    def.robot.urdf = R"(<robot name="meshbot">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial></link>
  <link name="top"><inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <visual><geometry><mesh filename="package://bot_meshes/box.stl"/></geometry></visual></link>
  <joint name="neck" type="revolute"><parent link="base"/><child link="top"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";
    def.joints.push_back({"neck", -57.29, 57.29, space::Unit::kDegree});
    def.limbs.push_back({"N", "neck", {0}});
    auto db = store::Database::Open(dir_.path() / "odori.sqlite");
    ASSERT_TRUE(db.ok()) << db.error().ToString();
    auto store = space::OpenSqliteStore(*db);
    ASSERT_TRUE(store.ok()) << store.error().ToString();
    ASSERT_TRUE((*store)->CreateSpace(space::DanceSpace(def)).ok());
  }

  // The server's spaces as `odori serve --mesh-path <mesh_paths>` holds them.
  std::unique_ptr<LoadedSpaces> Spaces(std::vector<std::filesystem::path> mesh_paths) {
    auto db = store::Database::Open(dir_.path() / "odori.sqlite");
    EXPECT_TRUE(db.ok());
    auto store = space::OpenSqliteStore(*db);
    EXPECT_TRUE(store.ok());
    robot::UrdfOptions urdf;
    urdf.mesh_paths = std::move(mesh_paths);
    urdf.ros_package_path = false;
    return std::make_unique<LoadedSpaces>(std::move(*store), std::move(urdf));
  }

  ScratchDir dir_{"loaded-spaces"};
};

TEST_F(LoadedSpacesTest, ASpacesRobotFindsItsMeshesWhereTheServerWasToldTheyAre) {
  auto told = Spaces({dir_.path() / "pkgs"});
  auto found = told->Named("meshbot");
  ASSERT_TRUE(found.ok()) << found.error().ToString();
  EXPECT_EQ((*found)->robot->meshes.files, 1);
  EXPECT_EQ((*found)->robot->meshes.not_found, 0);

  auto untold = Spaces({});
  auto missing = untold->Named("meshbot");
  ASSERT_TRUE(missing.ok()) << missing.error().ToString();
  EXPECT_EQ((*missing)->robot->meshes.not_found, 1);
  EXPECT_EQ((*missing)->robot->meshes.links_as_skeleton, 1) << "drawn all the same";
}

// What the server draws of a space's robot, through its render workers (each in a process of
// its own, the shapes sent over): the mesh where the server was told where it is, as this
// process draws it, and the skeleton it stands in for otherwise.
TEST_F(LoadedSpacesTest, TheServersPicturesOfAMeshRobotAreItsMeshes) {
  auto workers = renders::RenderService::Start({.workers = 1});
  ASSERT_TRUE(workers.ok()) << workers.error().ToString();
  auto here = renders::RenderService::Start({.workers = 1, .worker_processes = false});
  ASSERT_TRUE(here.ok()) << here.error().ToString();
  auto picture = [](LoadedSpaces& spaces, renders::RenderService& service, const std::string& key) {
    auto space = spaces.Named("meshbot");
    EXPECT_TRUE(space.ok());
    renders::RenderJob job;
    job.robot_key = key;
    job.model = &(*space)->robot->model;
    job.q = Eigen::VectorXd::Zero(job.model->num_positions());
    auto image = service.Submit(std::move(job)).get();
    EXPECT_TRUE(image.ok()) << image.error().ToString();
    return image.ok() ? *image->bytes : std::vector<std::uint8_t>{};
  };
  auto told = Spaces({dir_.path() / "pkgs"});
  auto untold = Spaces({});
  const std::vector<std::uint8_t> mesh = picture(*told, **workers, "meshbot with its mesh");
  ASSERT_FALSE(mesh.empty());
  EXPECT_EQ(mesh, picture(*told, **here, "meshbot with its mesh"));
  EXPECT_NE(mesh, picture(*untold, **workers, "meshbot as a skeleton"));
  EXPECT_GE((*workers)->metrics().worker_processes, 1) << "drawn in a worker process";
}

}  // namespace
}  // namespace odori::service
