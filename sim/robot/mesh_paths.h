#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace odori::robot {

/// The folders of $ROS_PACKAGE_PATH (colon-separated, empty entries skipped); none when unset.
std::vector<std::filesystem::path> RosPackagePath();

/// The package a `package://pkg/path` filename names ("pkg"), if it is one.
std::optional<std::string> PackageOf(std::string_view filename);

/// The files a URDF mesh filename may name, in the order to try them:
/// - `package://pkg/rest`: for each of `package_roots` in order, `root/rest` if the root is
///   itself the folder `pkg`, else `root/pkg/rest` (the ROS 1 convention); then `rest` beside
///   the URDF (`urdf_dir/rest`), where odori looked before it knew packages;
/// - `file:///abs/path` and absolute paths: that file; `file://rel` and relative paths: that file
///   in `urdf_dir`, then in each of `mesh_folders` (where a stored space's URDF, whose own
///   folder is forgotten, finds them: `--mesh-path`).
/// Other schemes (http://) and `package://pkg` without a path name no file.
std::vector<std::filesystem::path> MeshCandidates(
    std::string_view filename, const std::filesystem::path& urdf_dir,
    const std::vector<std::filesystem::path>& package_roots,
    const std::vector<std::filesystem::path>& mesh_folders = {});

}  // namespace odori::robot
