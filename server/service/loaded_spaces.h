#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/session/evolution.h"
#include "server/session/session_engine.h"
#include "server/space/dance_space.h"
#include "server/space/space_config.h"
#include "server/space/space_store.h"

namespace odori::service {

/// A stored space as the server holds it: loaded once, with its robot.
struct LoadedSpace {
  std::unique_ptr<space::DanceSpace> space;
  std::unique_ptr<space::RobotContext> robot;
  session::CandidateScreen balance_screen;  ///< made when a session first needs it
};

/// The spaces of the database, each loaded the first time something asks for it and then kept
/// (sessions and finished sessions' postures change the loaded copy as they change the file).
/// Service thread only.
class LoadedSpaces {
 public:
  /// Reads through `store` (the service thread's connection); each space's robot finds its
  /// meshes as `urdf` says.
  LoadedSpaces(std::unique_ptr<space::SpaceStore> store, robot::UrdfOptions urdf)
      : store_(std::move(store)), urdf_(std::move(urdf)) {}

  /// Every space the database holds, by name.
  Result<std::vector<std::string>> Names() { return store_->ListSpaces(); }
  /// The space called `name`, loaded; Error naming `space` if there is none, or why it does not
  /// load. The pointer stays valid as long as this object.
  Result<LoadedSpace*> Named(const std::string& name);
  /// The space's balance screen when `config` asks for one (empty otherwise).
  Result<session::CandidateScreen> ScreenFor(LoadedSpace& space,
                                             const session::SessionConfig& config);

 private:
  std::unique_ptr<space::SpaceStore> store_;
  robot::UrdfOptions urdf_;
  std::map<std::string, LoadedSpace> spaces_;
};

}  // namespace odori::service
