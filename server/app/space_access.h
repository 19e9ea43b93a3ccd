#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "server/space/space_config.h"
#include "server/space/space_store.h"

namespace odori::app {

/// Which database and space a command works on.
struct SpaceTarget {
  std::string db = "odori.sqlite";
  std::string space;
  /// Where the robot's `package://` meshes are (--mesh-path), before $ROS_PACKAGE_PATH.
  std::vector<std::string> mesh_paths;
  /// The command draws or dances the robot: what became of its meshes is worth a line.
  bool shows_robot = false;
};

/// Adds --db (or $ODORI_DB) and --space to a command.
void AddTargetOptions(CLI::App* cmd, SpaceTarget* target);

/// Adds --mesh-path to a command that draws or dances the space's robot, and has OpenSpace say
/// (one line, and where to look) when its meshes are not all found.
void AddRobotMeshOptions(CLI::App* cmd, SpaceTarget* target);

/// A store with one space loaded and its robot rebuilt.
struct OpenedSpace {
  std::unique_ptr<space::SpaceStore> store;
  std::unique_ptr<space::DanceSpace> space;
  std::unique_ptr<space::RobotContext> robot;
};

/// Opens the database (creating its folder), for commands that may create spaces.
Result<std::unique_ptr<space::SpaceStore>> OpenStore(const std::string& db);
/// Opens the database and loads the target space (the only one, if --space is not given).
Result<OpenedSpace> OpenSpace(const SpaceTarget& target);

}  // namespace odori::app
