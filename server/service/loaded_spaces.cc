#include "server/service/loaded_spaces.h"

#include <algorithm>

#include "server/evolve/balance_screen.h"

namespace odori::service {

Result<LoadedSpace*> LoadedSpaces::Named(const std::string& name) {
  if (auto it = spaces_.find(name); it != spaces_.end()) return &it->second;
  ODORI_ASSIGN_OR_RETURN(names, store_->ListSpaces());
  if (std::find(names.begin(), names.end(), name) == names.end())
    return Error{"space", "no space named '" + name + "'"};
  ODORI_ASSIGN_OR_RETURN(loaded, store_->LoadSpace(name));
  ODORI_ASSIGN_OR_RETURN(robot, space::LoadRobotContext(loaded.definition().robot, urdf_));
  LoadedSpace entry;
  entry.space = std::make_unique<space::DanceSpace>(std::move(loaded));
  entry.robot = std::make_unique<space::RobotContext>(std::move(robot));
  return &spaces_.emplace(name, std::move(entry)).first->second;
}

Result<session::CandidateScreen> LoadedSpaces::ScreenFor(LoadedSpace& space,
                                                         const session::SessionConfig& config) {
  if (!config.balance_check) return session::CandidateScreen{};
  if (!space.balance_screen) {
    ODORI_ASSIGN_OR_RETURN(screen, evolve::StaticBalanceScreen(*space.space, space.robot->model));
    space.balance_screen = std::move(screen);
  }
  return space.balance_screen;
}

}  // namespace odori::service
