#pragma once

#include <Eigen/Core>

#include "sim/robot/robot_model.h"

namespace odori::observe {

/// Where a dancer's feet are, for NAO's legs.
struct DancerFeet {
  /// Each ankle from the same side's hip, in the dancer's body frame (x forward, y left, z up),
  /// dancer units.
  Eigen::Vector3d left_ankle = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_ankle = Eigen::Vector3d::Zero();
  /// The ground seen from the body frame: a foot flat on the floor and facing where the dancer
  /// faces has this orientation.
  Eigen::Matrix3d R_body_ground = Eigen::Matrix3d::Identity();
  double leg_length = 1.0;  ///< the dancer's hip to ankle, dancer units
};

/// How well NAO's legs followed.
struct LegSolution {
  double position_error = 0.0;  ///< m, the worse ankle
  double rotation_error = 0.0;  ///< rad, the worse sole
};

/// NAO's legs by inverse kinematics: each ankle where the dancer's is relative to its hip,
/// scaled by the legs' lengths (NAO's hip to ankle over the dancer's), each sole flat on the
/// ground. Moves HipRoll, HipPitch, KneePitch, AnklePitch and AnkleRoll from the q given, within
/// their limits; HipYawPitch, shared by both legs, is kept.
LegSolution SolveLegs(const robot::RobotModel& nao, const DancerFeet& feet, Eigen::VectorXd* q);

}  // namespace odori::observe
