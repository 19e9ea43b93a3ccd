#include "server/app/space_access.h"

#include <filesystem>

#include "server/app/robot_files.h"
#include "server/space/sqlite_store.h"

namespace odori::app {

using space::DanceSpace;
using space::SpaceStore;

namespace {

Result<std::string> ResolveSpaceName(SpaceStore& store, const SpaceTarget& t) {
  if (!t.space.empty()) return t.space;
  auto names = store.ListSpaces();
  if (!names.ok()) return names.error();
  if (names->size() == 1) return names->front();
  if (names->empty()) return Fail(t.db, "holds no space yet: run 'odori space init' first");
  return Fail(t.db, "holds several spaces: choose one with --space");
}

}  // namespace

void AddTargetOptions(CLI::App* cmd, SpaceTarget* t) {
  cmd->add_option("--db", t->db, "SQLite database file")
      ->envname("ODORI_DB")
      ->capture_default_str();
  cmd->add_option("--space", t->space, "space name (default: the only space in the database)");
}

void AddRobotMeshOptions(CLI::App* cmd, SpaceTarget* t) {
  AddMeshPathOption(cmd, &t->mesh_paths);
  t->shows_robot = true;
}

Result<std::unique_ptr<SpaceStore>> OpenStore(const std::string& db) {
  const std::filesystem::path path(db);
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  return space::OpenSqliteStore(path);
}

Result<OpenedSpace> OpenSpace(const SpaceTarget& t) {
  OpenedSpace out;
  auto store = OpenStore(t.db);
  if (!store.ok()) return store.error();
  out.store = std::move(*store);
  auto name = ResolveSpaceName(*out.store, t);
  if (!name.ok()) return name.error();
  auto loaded = out.store->LoadSpace(*name);
  if (!loaded.ok()) return loaded.error();
  out.space = std::make_unique<DanceSpace>(std::move(*loaded));
  auto robot = space::LoadRobotContext(out.space->definition().robot, UrdfOptionsFor(t.mesh_paths));
  if (!robot.ok()) return robot.error();
  if (t.shows_robot) PrintMeshNotes(robot->meshes);
  out.robot = std::make_unique<space::RobotContext>(std::move(*robot));
  return out;
}

}  // namespace odori::app
