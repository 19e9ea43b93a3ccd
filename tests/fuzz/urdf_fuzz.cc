// Any bytes as URDF text: the loader never crashes, and a robot it accepts has consistent
// limits and finite forward kinematics at its neutral configuration.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "sim/robot/kinematics.h"
#include "sim/robot/urdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 16)) return 0;
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  auto loaded = odori::robot::LoadUrdfString(xml, "fuzz.urdf", "/nonexistent");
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
  return 0;
}
