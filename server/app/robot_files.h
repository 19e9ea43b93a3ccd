#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "common/result.h"
#include "sim/robot/urdf_loader.h"

namespace odori::app {

/// `--mesh-path DIR` (repeatable) on a command that loads a URDF: folders holding (or being) the
/// packages its `package://` meshes name, searched before $ROS_PACKAGE_PATH.
void AddMeshPathOption(CLI::App* cmd, std::vector<std::string>* mesh_paths);

/// The loader's options for meshes looked for in `mesh_paths`, then $ROS_PACKAGE_PATH.
robot::UrdfOptions UrdfOptionsFor(const std::vector<std::string>& mesh_paths);

/// What became of a robot's meshes, on stderr, when not every one was read: the summary line,
/// and a note naming the packages to give with --mesh-path.
void PrintMeshNotes(const robot::MeshReport& meshes);

/// Loads a URDF and its meshes (from `mesh_paths`, then $ROS_PACKAGE_PATH, then beside the
/// file), printing its warnings on stderr: one line sums up the meshes not found and what is
/// drawn instead, and a note names the packages to give.
Result<robot::LoadedRobot> LoadRobotFile(const std::string& urdf,
                                         const std::vector<std::string>& mesh_paths);

/// The same for a URDF's text as a stored space keeps it (`name` names it in messages; relative
/// mesh paths are taken from the current folder).
Result<robot::LoadedRobot> LoadRobotText(const std::string& urdf_text, const std::string& name,
                                         const std::vector<std::string>& mesh_paths);

}  // namespace odori::app
