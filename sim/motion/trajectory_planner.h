#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/result.h"
#include "sim/motion/joint_trajectory.h"
#include "sim/robot/keypose.h"
#include "sim/robot/robot_model.h"

namespace odori::motion {

using robot::Keypose;

struct TrajectoryOptions {
  double sample_period = 0.01;     ///< s (NAO's motion cycle is 10 ms)
  int layers = 5;                  ///< hierarchical B-spline layers (Fig. 11 of the paper: 5)
  double acceleration_time = 0.1;  ///< see LimitsOf
  double speed_fraction = 1.0;     ///< see LimitsOf
  double blend_duration = 0.2;     ///< s, Eq. 9-10 blend across a keypose whose sides differ
  double keypose_window = 0.1;     ///< s either side of a keypose that the fit samples densely
};

/// Where a joint could not keep every layer of a segment (Eq. 8): it used `layers` layers, the
/// last one scaled by `weight`.
struct LayerReduction {
  int segment = 0;  ///< between keypose `segment` and `segment + 1`
  int q_index = 0;
  int layers = 0;
  double weight = 1.0;
};

/// A joint that even its coarsest layer drove past a limit, so a limit-respecting tracker
/// followed it instead, and how far that left it from its keyposes.
struct FilteredJoint {
  int q_index = 0;
  double max_keypose_error = 0.0;  ///< rad
};

struct TrajectoryReport {
  int layers = 0;  ///< layers in the decomposition, the exact remainder included
  std::vector<LayerReduction> reductions;
  std::vector<FilteredJoint> filtered;
  double max_keypose_error = 0.0;  ///< rad, over all joints and keyposes
  double overrun = 0.0;            ///< s the trajectory runs past the last keypose to come to rest
};

struct PlannedTrajectory {
  JointTrajectory trajectory;
  TrajectoryReport report;
};

/// Joint trajectories through the keyposes (second paper, V-C): the cubic interpolation of
/// Eq. 3 through every keypose at zero velocity, decomposed into hierarchical B-spline layers;
/// then, per segment between keyposes and per joint, the most layers n and the largest weight
/// w_n of the last that keep the joint within its angle, velocity and acceleration limits
/// (Eq. 8, where for a revolute joint the product of quaternion powers is the weighted sum of
/// angles); neighbouring segments that differ are blended with alpha (Eq. 9-10). Every sample of
/// the result is within the limits. Mimic joints follow their masters.
///
/// Errors name the keypose and joint: fewer than two keyposes, times that do not increase,
/// configurations of the wrong size, values that are not finite or outside the joint's range.
Result<PlannedTrajectory> PlanTrajectory(const robot::RobotModel& model,
                                         const std::vector<Keypose>& keyposes,
                                         const TrajectoryOptions& options = {});

/// Brings every joint within its limits by following the trajectory with a tracker that never
/// exceeds them (speed, acceleration, braking before the range ends), extending the trajectory
/// until it comes to rest. Joints already within limits are left exactly as they are. Returns
/// the q indices it changed.
std::vector<int> EnforceLimits(const JointLimits& limits, JointTrajectory* trajectory);

/// Keypose validation shared by planning and playback (see PlanTrajectory's errors).
Result<void> ValidateKeyposes(const robot::RobotModel& model, const std::vector<Keypose>& keyposes);

}  // namespace odori::motion
