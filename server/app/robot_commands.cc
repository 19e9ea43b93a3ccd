// `odori robot ...`: load a URDF and look at it (joints, mass, centre of mass, key frames).
#include <cmath>
#include <cstdio>
#include <memory>

#include "server/app/commands.h"
#include "server/app/joint_settings.h"
#include "server/app/robot_files.h"
#include "sim/robot/coupling_limits.h"
#include "sim/robot/kinematics.h"
#include "sim/robot/urdf_loader.h"

namespace odori::app {
namespace {

struct RobotArgs {
  std::string urdf;
  std::vector<std::string> mesh_paths;
  std::string couplings;
  std::vector<std::string> set;  // NAME=DEGREES
};

int RunInfo(const RobotArgs& a) {
  auto loaded = LoadRobotFile(a.urdf, a.mesh_paths);
  if (!loaded.ok()) return ReportError(loaded.error());
  const robot::RobotModel& model = loaded->model;

  // Configuration: the zero pose, with JOINT=DEGREES overrides (hands: JOINT=FRACTION).
  auto configured = ConfigurationFromSettings(model, a.set, /*inside_limits=*/false);
  if (!configured.ok()) return ReportError(configured.error());
  const Eigen::VectorXd& q = *configured;

  std::printf("robot %s: %zu links, %zu joints, %d positions, mass %.5f kg\n", model.name().c_str(),
              model.links().size(), model.joints().size(), model.num_positions(),
              model.total_mass());
  for (int j : model.position_joints()) {
    const robot::Joint& joint = model.joints()[j];
    std::printf("  %-16s [% .5f, % .5f] v %.3f effort %.3f%s\n", joint.name.c_str(), joint.lower,
                joint.upper, joint.velocity, joint.effort,
                joint.mimic ? (" mimics " + model.joints()[joint.mimic->master].name).c_str() : "");
  }
  // What its pictures are made of: the meshes read, and the stand-ins for those missing.
  const robot::MeshReport& meshes = loaded->meshes;
  if (meshes.files > 0)
    std::printf(
        "meshes: %d files, %d read (%zu triangles), %d not found, %d unreadable; "
        "links drawn from collision shapes %d, as a skeleton %d\n",
        meshes.files, meshes.files - meshes.not_found - meshes.unreadable, meshes.triangles,
        meshes.not_found, meshes.unreadable, meshes.links_from_collisions,
        meshes.links_as_skeleton);
  robot::KinematicsData data(model);
  robot::ForwardKinematics(model, q, &data);
  std::printf("centre of mass (root frame): % .4f % .4f % .4f m\n", data.p_WCom.x(),
              data.p_WCom.y(), data.p_WCom.z());
  for (const char* frame : {"Head", "l_gripper", "r_gripper", "l_sole", "r_sole"}) {
    if (!model.FindLink(frame)) continue;
    const Eigen::Vector3d p = robot::LinkPose(model, data, frame).translation();
    std::printf("  %-10s % .4f % .4f % .4f m\n", frame, p.x(), p.y(), p.z());
  }
  if (!a.couplings.empty()) {
    auto limits = robot::CouplingLimits::LoadFile(a.couplings);
    if (!limits.ok()) return ReportError(limits.error());
    if (auto v = limits->Validate(model); !v.ok()) return ReportError(v.error());
    auto violations = limits->Check(model, q);
    std::printf("coupling limits: %zu violated\n", violations.size());
    for (const auto& v : violations) std::printf("  %s\n", v.ToString().c_str());
  }
  return 0;
}

}  // namespace

void AddRobotCommands(CLI::App& app, Action* action) {
  CLI::App* robot = app.add_subcommand("robot", "robot models: load a URDF, kinematics at a pose");
  robot->require_subcommand(1);
  auto args = std::make_shared<RobotArgs>();
  auto* cmd =
      robot->add_subcommand("info", "joints, mass, centre of mass and key frames at a pose");
  cmd->add_option("urdf", args->urdf, "URDF file")->required();
  AddMeshPathOption(cmd, &args->mesh_paths);
  cmd->add_option("--coupling-limits", args->couplings, "odori-coupling-limits JSON to check");
  cmd->add_option("--set", args->set, "JOINT=DEGREES (hands: JOINT=FRACTION), repeatable");
  cmd->callback([=] { *action = [=] { return RunInfo(*args); }; });
}

}  // namespace odori::app
