#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/space/dance_space.h"
#include "sim/robot/coupling_limits.h"
#include "sim/robot/robot_model.h"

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
Result<LoadedDefinition> LoadSpaceConfig(const std::filesystem::path& path);

/// The robot a space was made for, ready for kinematics and checks.
struct RobotContext {
  robot::RobotModel model;
  robot::CouplingLimits couplings;
};

/// Rebuilds the robot from the texts a space keeps.
Result<RobotContext> LoadRobotContext(const RobotSource& source);

}  // namespace odori::space
