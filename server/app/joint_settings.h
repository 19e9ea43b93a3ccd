#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/result.h"
#include "sim/robot/robot_model.h"

namespace odori::app {

/// A configuration from `--set JOINT=VALUE` items: degrees for angles, 0..1 for NAO's hands
/// (joints named *Hand). Unset joints are 0, or 0 held inside their limits with
/// `inside_limits` (NAO's elbow rolls exclude 0). Mimic joints follow their masters.
/// Error names the item that is malformed or names no movable joint.
Result<Eigen::VectorXd> ConfigurationFromSettings(const robot::RobotModel& model,
                                                  const std::vector<std::string>& items,
                                                  bool inside_limits);

}  // namespace odori::app
