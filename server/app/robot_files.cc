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

namespace {

robot::UrdfOptions OptionsFor(const std::vector<std::string>& mesh_paths) {
  robot::UrdfOptions options;
  options.mesh_paths.assign(mesh_paths.begin(), mesh_paths.end());
  return options;
}

// What loading noticed, on stderr, and where to look for missing packages.
void PrintWarnings(const robot::LoadedRobot& loaded) {
  for (const std::string& w : loaded.warnings)
    std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
  if (loaded.meshes.missing_packages.empty()) return;
  std::string packages;
  for (const std::string& p : loaded.meshes.missing_packages)
    packages += (packages.empty() ? "" : ", ") + p + "/";
  std::fprintf(stderr,
               "odori: note: give --mesh-path DIR with DIR holding %s (or add it to "
               "ROS_PACKAGE_PATH) to draw the meshes\n",
               packages.c_str());
}

}  // namespace

Result<robot::LoadedRobot> LoadRobotFile(const std::string& urdf,
                                         const std::vector<std::string>& mesh_paths) {
  ODORI_ASSIGN_OR_RETURN(loaded, robot::LoadUrdfFile(urdf, OptionsFor(mesh_paths)));
  PrintWarnings(loaded);
  return loaded;
}

Result<robot::LoadedRobot> LoadRobotText(const std::string& urdf_text, const std::string& name,
                                         const std::vector<std::string>& mesh_paths) {
  ODORI_ASSIGN_OR_RETURN(loaded, robot::LoadUrdfString(urdf_text, "robot '" + name + "'", ".",
                                                       OptionsFor(mesh_paths)));
  PrintWarnings(loaded);
  return loaded;
}

}  // namespace odori::app
