#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/result.h"
#include "sim/robot/robot_model.h"

namespace odori::robot {

/// A model read from a URDF, with what was noticed but did not stop loading (missing mesh files,
/// links without inertia). Warnings are for the caller to show; the library prints nothing.
struct LoadedRobot {
  RobotModel model;
  std::vector<std::string> warnings;
};

/// Reads a URDF file into odori's kinematic tree.
/// Mesh filenames are resolved relative to the file's folder (`file://` and `package://name/`
/// prefixes are stripped); a mesh that is not on disk is dropped with a warning. Returns an Error
/// naming the file and the problem when the XML is malformed, a joint type is unsupported
/// (floating, planar), a limit or mass is inconsistent, or a mimic master is missing.
Result<LoadedRobot> LoadUrdfFile(const std::filesystem::path& path);

/// Same as LoadUrdfFile for URDF text; `source_name` names it in messages and `base_dir` is where
/// relative mesh paths are looked up.
Result<LoadedRobot> LoadUrdfString(std::string_view xml, std::string_view source_name,
                                   const std::filesystem::path& base_dir);

}  // namespace odori::robot
