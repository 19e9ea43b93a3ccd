#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "sim/robot/mesh_library.h"
#include "sim/robot/robot_model.h"

namespace odori::robot {

/// Where a URDF's meshes are looked for, and read.
struct UrdfOptions {
  /// Folders for `package://pkg/...` meshes, searched first, in order: each holds `pkg/` or is
  /// it (`odori ... --mesh-path DIR`); relative mesh paths are looked for in them too, after
  /// the URDF's own folder.
  std::vector<std::filesystem::path> mesh_paths;
  /// Then the folders of $ROS_PACKAGE_PATH, the same way.
  bool ros_package_path = true;
  /// Reads and shares the mesh files; null for SharedMeshLibrary().
  MeshLibrary* meshes = nullptr;
};

/// What became of the mesh files a URDF names.
struct MeshReport {
  int files = 0;                  ///< distinct mesh filenames in the URDF
  int not_found = 0;              ///< of them, found nowhere searched
  int unreadable = 0;             ///< found, but not a mesh odori can read
  std::size_t triangles = 0;      ///< in the meshes read
  int links_from_collisions = 0;  ///< links drawn from collision shapes for missing visuals
  int links_as_skeleton = 0;      ///< links drawn as a skeleton instead
  /// Packages of the `package://` meshes not found.
  std::set<std::string> missing_packages;
  /// One line saying what is missing, what was searched and what is drawn instead; empty when
  /// every mesh was read. It is also among the warnings.
  std::string summary;
};

/// A model read from a URDF, with what was noticed but did not stop loading (missing mesh files,
/// links without inertia). Warnings are for the caller to show; the library prints nothing.
struct LoadedRobot {
  RobotModel model;
  std::vector<std::string> warnings;
  MeshReport meshes;
};

/// Reads a URDF file into odori's kinematic tree. Meshes are resolved as MeshCandidates says
/// (`package://` through `options`, relative and `file://` paths from the file's folder) and read
/// through the mesh library, each file once. A mesh that cannot be found or read is left out of
/// the link's shapes and counted in `meshes`; one warning sums them all up, and the links it
/// leaves without a picture get stand-ins (see ChooseAppearance). Returns an Error naming the
/// file and the problem when the XML is malformed, a joint type is unsupported (floating,
/// planar), a limit, mass or mesh scale is inconsistent, or a mimic master is missing.
Result<LoadedRobot> LoadUrdfFile(const std::filesystem::path& path,
                                 const UrdfOptions& options = {});

/// Same as LoadUrdfFile for URDF text; `source_name` names it in messages and `base_dir` is where
/// relative mesh paths are looked up.
Result<LoadedRobot> LoadUrdfString(std::string_view xml, std::string_view source_name,
                                   const std::filesystem::path& base_dir,
                                   const UrdfOptions& options = {});

}  // namespace odori::robot
