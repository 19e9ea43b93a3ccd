#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "sim/robot/robot_model.h"

namespace odori::robot {

/// The joints from the root link down to `link`, root first (the joints that move it).
std::vector<int> PathFromRoot(const RobotModel& model, int link);

/// Pose of the link at the end of `path` in the root link's frame, for configuration q (mimic
/// joints follow their masters). Only the path is computed: cheap enough for a solver that calls
/// it thousands of times.
Eigen::Isometry3d PoseAlongPath(const RobotModel& model, const std::vector<int>& path,
                                const Eigen::VectorXd& q);

/// How close a solve came.
struct IkResult {
  double position_error = 0.0;  ///< m
  double rotation_error = 0.0;  ///< rad
  bool at_limit = false;        ///< some moved joint ended at a limit
};

/// Inverse kinematics of one link: moves the q entries in `moved` (within their limits, others
/// untouched) so that `link` reaches X_target in the root frame, position first and orientation
/// weighted by `rotation_weight` (m per rad). Damped Gauss-Newton from the q given; an
/// unreachable target ends at the nearest reachable pose, which the errors measure.
IkResult SolveLinkPose(const RobotModel& model, int link, const Eigen::Isometry3d& X_target,
                       const std::vector<int>& moved, Eigen::VectorXd* q,
                       double rotation_weight = 0.05);

}  // namespace odori::robot
