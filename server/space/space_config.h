#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "sim/robot/coupling_limits.h"
#include "sim/robot/robot_model.h"
#include "sim/robot/urdf_loader.h"

namespace odori::space {

/// A space definition read from an `odori-space-config` file (see data/spaces/), with what was
/// noticed on the way (e.g. URDF warnings).
struct LoadedDefinition {
  SpaceDefinition definition;
  std::vector<std::string> warnings;
};

/// Reads a space config: the robot's URDF and coupling limits (paths relative to the config
/// file), the limbs with their joints, constraints D_i, neighbourhoods d_i and capacities, the
/// joints counted in percent (NAO's hands), and optional narrower domains. Each joint's domain
/// B_i is the robot's joint limit in degrees (percent), rounded inward to 0.01.
/// Errors name the file and field.
/// `urdf` says where the URDF's meshes are looked for (they draw the robot; the space keeps only
/// the URDF's text, so later commands say again where they are).
Result<LoadedDefinition> LoadSpaceConfig(const std::filesystem::path& path,
                                         const robot::UrdfOptions& urdf = {});

/// The robot a space was made for, ready for kinematics and checks.
struct RobotContext {
  robot::RobotModel model;
  robot::CouplingLimits couplings;
  robot::MeshReport meshes;  ///< what became of the URDF's meshes (odori's NAO has none)
};

/// Rebuilds the robot from the texts a space keeps, its meshes looked for as `urdf` says
/// (relative mesh paths from the current folder).
Result<RobotContext> LoadRobotContext(const RobotSource& source,
                                      const robot::UrdfOptions& urdf = {});

}  // namespace odori::space
