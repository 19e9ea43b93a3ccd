// Loading a URDF from the command line: where its meshes are, and what is said about them.
#include "server/app/robot_files.h"

#include <cstdio>

namespace odori::app {

void AddMeshPathOption(CLI::App* cmd, std::vector<std::string>* mesh_paths) {
  cmd->add_option("--mesh-path", *mesh_paths,
                  "folder holding (or being) the packages of package:// meshes, repeatable; "
                  "searched before $ROS_PACKAGE_PATH")
      ->check(CLI::ExistingDirectory);
}

Result<robot::LoadedRobot> LoadRobotFile(const std::string& urdf,
                                         const std::vector<std::string>& mesh_paths) {
  robot::UrdfOptions options;
  options.mesh_paths.assign(mesh_paths.begin(), mesh_paths.end());
  auto loaded = robot::LoadUrdfFile(urdf, options);
  if (!loaded.ok()) return loaded.error();
  for (const std::string& w : loaded->warnings)
    std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
  if (!loaded->meshes.missing_packages.empty()) {
    std::string packages;
    for (const std::string& p : loaded->meshes.missing_packages)
      packages += (packages.empty() ? "" : ", ") + p + "/";
    std::fprintf(stderr,
                 "odori: note: give --mesh-path DIR with DIR holding %s (or add it to "
                 "ROS_PACKAGE_PATH) to draw the meshes\n",
                 packages.c_str());
  }
  return loaded;
}

}  // namespace odori::app
