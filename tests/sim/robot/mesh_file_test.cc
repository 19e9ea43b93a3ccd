#include "sim/robot/mesh_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/robot/mesh_library.h"
#include "tests/sim/robot/mesh_files.h"

namespace odori::robot {
namespace {

using ::testing::HasSubstr;
using testing::ScratchDir;

const Eigen::Vector3d kLo(0.0, 0.0, 0.0), kHi(10.0, 20.0, 30.0);

void ExpectBounds(const TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  EXPECT_LT((mesh.bounds.min().cast<double>() - lo).norm(), 1e-5)
      << mesh.bounds.min().transpose() << " vs " << lo.transpose();
  EXPECT_LT((mesh.bounds.max().cast<double>() - hi).norm(), 1e-5)
      << mesh.bounds.max().transpose() << " vs " << hi.transpose();
}

// Every vertex has a unit normal that is one of the box's face normals.
void ExpectFlatBoxNormals(const TriangleMesh& mesh) {
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::Vector3f n = Eigen::Vector3f::Map(mesh.vertices.data() + 6 * i + 3);
    EXPECT_NEAR(n.norm(), 1.0f, 1e-4f) << "vertex " << i;
    EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0f, 1e-4f) << "vertex " << i << ": " << n.transpose();
  }
}

TEST(MeshFileTest, AsciiStlWithZeroNormalsIsShadedFromItsFaces) {
  ScratchDir dir("mesh-file");
  auto mesh = ReadMeshFile(dir.Write("box.stl", testing::AsciiStlBox(kLo, kHi)));
  ASSERT_TRUE(mesh.ok()) << mesh.error().ToString();
  EXPECT_EQ(mesh->triangle_count(), 12u);
  EXPECT_EQ(mesh->vertex_count(), 24u) << "four corners a face, each face flat";
  ExpectBounds(*mesh, kLo, kHi);
  ExpectFlatBoxNormals(*mesh);
  ASSERT_EQ(mesh->parts.size(), 1u);
  EXPECT_FALSE(mesh->parts[0].diffuse) << "STL has no colour";
  EXPECT_TRUE(MeshIsWellFormed(*mesh));
  EXPECT_EQ(mesh->id, MeshDigest(*mesh));
}

TEST(MeshFileTest, BinaryStlReadsTheSameBox) {
  ScratchDir dir("mesh-file");
  auto binary = ReadMeshFile(dir.Write("box_bin.stl", testing::BinaryStlBox(kLo, kHi)));
  auto ascii = ReadMeshFile(dir.Write("box.stl", testing::AsciiStlBox(kLo, kHi)));
  ASSERT_TRUE(binary.ok()) << binary.error().ToString();
  ASSERT_TRUE(ascii.ok());
  EXPECT_EQ(binary->triangle_count(), 12u);
  ExpectBounds(*binary, kLo, kHi);
  ExpectFlatBoxNormals(*binary);
  EXPECT_EQ(binary->id, ascii->id) << "the same triangles, the same id";
}

TEST(MeshFileTest, ObjTakesItsMaterialsDiffuseColour) {
  ScratchDir dir("mesh-file");
  dir.Write("box.mtl", testing::Mtl("green", {0.1, 0.8, 0.2}));
  auto mesh = ReadMeshFile(dir.Write("box.obj", testing::ObjBox(kLo, kHi, "box.mtl", "green")));
  ASSERT_TRUE(mesh.ok()) << mesh.error().ToString();
  EXPECT_EQ(mesh->triangle_count(), 12u);
  ExpectBounds(*mesh, kLo, kHi);
  ExpectFlatBoxNormals(*mesh);
  ASSERT_EQ(mesh->parts.size(), 1u);
  ASSERT_TRUE(mesh->parts[0].diffuse);
  EXPECT_TRUE(mesh->parts[0].diffuse->isApprox(Eigen::Vector3f(0.1f, 0.8f, 0.2f), 1e-5f));
}

TEST(MeshFileTest, ColladaUnitsScaleToMetresAndZUpStaysUp) {
  ScratchDir dir("mesh-file");
  auto mesh =
      ReadMeshFile(dir.Write("box.dae", testing::DaeBox(kLo, kHi, 0.01, "Z_UP", {0.9, 0.1, 0.1})));
  ASSERT_TRUE(mesh.ok()) << mesh.error().ToString();
  EXPECT_EQ(mesh->triangle_count(), 12u);
  ExpectBounds(*mesh, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0.2, 0.3));
  ASSERT_EQ(mesh->parts.size(), 1u);
  ASSERT_TRUE(mesh->parts[0].diffuse);
  EXPECT_TRUE(mesh->parts[0].diffuse->isApprox(Eigen::Vector3f(0.9f, 0.1f, 0.1f), 1e-5f));
}

TEST(MeshFileTest, ColladaYUpTurnsItsUpToZ) {
  ScratchDir dir("mesh-file");
  auto mesh =
      ReadMeshFile(dir.Write("box.dae", testing::DaeBox(kLo, kHi, 0.01, "Y_UP", {0.9, 0.1, 0.1})));
  ASSERT_TRUE(mesh.ok()) << mesh.error().ToString();
  // The file's y (20 units) is up; its z (30 units, towards the viewer) becomes -y.
  ExpectBounds(*mesh, Eigen::Vector3d(0, -0.3, 0), Eigen::Vector3d(0.1, 0, 0.2));
}

TEST(MeshFileTest, BadFilesAreErrorsNamingThem) {
  ScratchDir dir("mesh-file");
  const auto garbage = dir.Write("garbage.stl", "solid nothing\nthis is not an STL file at all\n");
  auto bad = ReadMeshFile(garbage);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error().ToString(), HasSubstr("garbage.stl"));
  const auto empty = dir.Write("empty.obj", "v 0 0 0\nv 1 0 0\n");
  auto none = ReadMeshFile(empty);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error().ToString(), HasSubstr("empty.obj"));
  auto missing = ReadMeshFile(dir.path() / "absent.stl");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error().ToString(), HasSubstr("absent.stl"));
}

TEST(MeshLibraryTest, AFileIsReadOnceWhileItIsHeld) {
  ScratchDir dir("mesh-library");
  const auto path = dir.Write("box.stl", testing::AsciiStlBox(kLo, kHi));
  MeshLibrary library;
  auto a = library.Get(path);
  auto b = library.Get(dir.path() / "." / "box.stl");  // the same file by another name
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->get(), b->get());
  EXPECT_EQ(library.reads(), 1u);
  // Once nobody holds it, it is freed and read again when asked for.
  const std::uint64_t id = (*a)->id;
  a = Fail("", "");
  b = Fail("", "");
  auto c = library.Get(path);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ((*c)->id, id);
  EXPECT_EQ(library.reads(), 2u);
  // A file changed on disk (another size) is read again.
  dir.Write("box.stl", testing::AsciiStlBox(kLo, 10 * kHi));
  auto d = library.Get(path);
  ASSERT_TRUE(d.ok());
  EXPECT_NE((*d)->id, id);
  EXPECT_FALSE(library.Get(dir.path() / "absent.stl").ok());
}

}  // namespace
}  // namespace odori::robot
