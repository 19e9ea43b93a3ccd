// Loading a URDF from the command line: where its meshes are, and what is said about them.
#include "server/app/robot_files.h"

#include <cstdio>

namespace odori::app {

void AddMeshPathOption(CLI::App* cmd, std::vector<std::string>* mesh_paths) {
  cmd->add_option("--mesh-path", *mesh_paths,
                  "folder holding (or being) the packages of package:// meshes, repeatable; "
                  "searched before $ROS_PACKAGE_PATH (relative mesh paths too, after the "
                  "URDF's folder)")
      ->check(CLI::ExistingDirectory);
}

robot::UrdfOptions UrdfOptionsFor(const std::vector<std::string>& mesh_paths) {
  robot::UrdfOptions options;
  options.mesh_paths.assign(mesh_paths.begin(), mesh_paths.end());
  return options;
}

namespace {

// Where to look for the packages whose meshes were not found.
void PrintPackageNote(const robot::MeshReport& meshes) {
  if (meshes.missing_packages.empty()) return;
  std::string packages;
  for (const std::string& p : meshes.missing_packages)
    packages += (packages.empty() ? "" : ", ") + p + "/";
  std::fprintf(stderr,
               "odori: note: give --mesh-path DIR with DIR holding %s (or add it to "
               "ROS_PACKAGE_PATH) to draw the meshes\n",
               packages.c_str());
}

// What loading noticed (the meshes' summary among it), on stderr.
void PrintWarnings(const robot::LoadedRobot& loaded) {
  for (const std::string& w : loaded.warnings)
    std::fprintf(stderr, "odori: warning: %s\n", w.c_str());
  PrintPackageNote(loaded.meshes);
}

}  // namespace

void PrintMeshNotes(const robot::MeshReport& meshes) {
  if (!meshes.summary.empty()) std::fprintf(stderr, "odori: warning: %s\n", meshes.summary.c_str());
  PrintPackageNote(meshes);
}

Result<robot::LoadedRobot> LoadRobotFile(const std::string& urdf,
                                         const std::vector<std::string>& mesh_paths) {
  ODORI_ASSIGN_OR_RETURN(loaded, robot::LoadUrdfFile(urdf, UrdfOptionsFor(mesh_paths)));
  PrintWarnings(loaded);
  return loaded;
}

Result<robot::LoadedRobot> LoadRobotText(const std::string& urdf_text, const std::string& name,
                                         const std::vector<std::string>& mesh_paths) {
  ODORI_ASSIGN_OR_RETURN(loaded, robot::LoadUrdfString(urdf_text, "robot '" + name + "'", ".",
                                                       UrdfOptionsFor(mesh_paths)));
  PrintWarnings(loaded);
  return loaded;
}

}  // namespace odori::app
