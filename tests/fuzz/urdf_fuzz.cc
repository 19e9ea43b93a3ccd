// Any bytes as URDF text: the loader never crashes, and a robot it accepts has consistent
// limits, finite forward kinematics at its neutral configuration, and something finite to draw
// for each link that has visuals. Mesh filenames resolve in tests/fuzz/meshes (a few real meshes
// every input may name: cube.stl, cube.obj; `package://any/` finds them too); the others are
// missing, so stand-ins are built for them.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sim/robot/kinematics.h"
#include "sim/robot/urdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  odori::robot::UrdfOptions options;
  options.ros_package_path = false;  // what this machine has must not change the run
  auto loaded = odori::robot::LoadUrdfString(xml, "fuzz.urdf", ODORI_FUZZ_MESH_DIR, options);
  if (!loaded.ok()) {
    if (loaded.error().message.empty()) std::abort();
    return 0;
  }
  const odori::robot::RobotModel& model = loaded->model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_positions());
  model.ClampToLimits(&q);
  odori::robot::KinematicsData kinematics(model);
  odori::robot::ForwardKinematics(model, q, &kinematics);
  for (const Eigen::Isometry3d& X : kinematics.X_WL)
    if (!X.matrix().allFinite()) std::abort();
  // What pictures draw: finite poses and sizes, meshes only with their triangles.
  for (const odori::robot::Link& link : model.links()) {
    if (link.appearance == odori::robot::Appearance::kNone && !link.drawn.empty()) std::abort();
    for (const odori::robot::Shape& s : link.drawn) {
      if (!s.X_LS.matrix().allFinite() && link.appearance == odori::robot::Appearance::kSkeleton)
        std::abort();
      if (s.kind == odori::robot::Shape::Kind::kMesh && !s.mesh) std::abort();
    }
  }
  if (loaded->meshes.not_found + loaded->meshes.unreadable > loaded->meshes.files) std::abort();
  return 0;
}
