#pragma once

#include <Eigen/Core>

#include "sim/robot/coupling_limits.h"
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
  /// When above 0 (dancer units): both ankles stand on one floor this far below the middle of
  /// the hips, along the ground's up, and only the ankles' offsets along the floor come from
  /// left_ankle and right_ankle. NAO's depth is this one scaled, kept between `min_depth` of its
  /// leg and where both legs reach `max_depth` of theirs.
  double floor_depth = 0.0;
  double min_depth = 0.8;   ///< share of NAO's leg: the deepest squat
  double max_depth = 0.95;  ///< share of NAO's leg: the straightest legs
};

/// How well NAO's legs followed.
struct LegSolution {
  double position_error = 0.0;  ///< m, the worse ankle
  double rotation_error = 0.0;  ///< rad, the worse sole
  /// With a floor (DancerFeet::floor_depth): how far the soles are from both lying flat on it,
  /// m between the ankles' heights over it and rad of the worse sole's tilt from it.
  double level_error = 0.0;
  double tilt_error = 0.0;
  int attempts = 1;  ///< StandLegs: the tries it took
};

/// NAO's legs by inverse kinematics: each ankle where the dancer's is relative to its hip,
/// scaled by the legs' lengths (NAO's hip to ankle over the dancer's), each sole flat on the
/// ground (with `floor_depth`, both on one floor). Moves HipRoll, HipPitch, KneePitch,
/// AnklePitch and AnkleRoll from the q given, within their limits; HipYawPitch, shared by both
/// legs, is kept.
LegSolution SolveLegs(const robot::RobotModel& nao, const DancerFeet& feet, Eigen::VectorXd* q);

/// NAO's legs on both feet: SolveLegs, then the coupling tables' clamp (which may tip a sole),
/// checked; while the soles are not both flat on the floor (within 2 mm and 0.03 rad: what the
/// balance planner counts as on the ground, halved), again from `q` with the feet's offsets along
/// the floor and the torso's lean shrunk, down to standing straight over both feet. `feet` needs
/// a floor_depth.
LegSolution StandLegs(const robot::RobotModel& nao, const robot::CouplingLimits& couplings,
                      const DancerFeet& feet, Eigen::VectorXd* q);

/// How far NAO's feet may stray from under its hips in a keypose, and how fast they move from
/// one keypose's place to the next, as shares of the dancer's leg length (hip to ankle): a stance
/// NAO holds on both feet, and leaves for the next by sliding its feet, not stepping.
struct StanceLimits {
  double forward = 0.2;   ///< an ankle ahead of or behind its hip, at most
  double outward = 0.15;  ///< an ankle to the side, away from the other leg, at most
  double inward = 0.05;   ///< an ankle towards the other leg, at most (the feet never cross)
  double slide = 0.05;    ///< per second: how far an ankle moves along the floor from its hip
  double crouch = 0.8;    ///< NAO's ankles at least this share of its leg below its hips
  double stretch = 0.95;  ///< and at most this share: knees a little bent, as NAO dances
  double tilt = 0.17;     ///< rad: the most the torso leans from upright over the feet
};

/// NAO's feet keypose after keypose, standable in place: both on the floor (a lifted foot is put
/// down where it is, since between beats NAO has no time to shift its weight onto the other
/// foot), each within the limits of its hip in the dancer's heading frame and moving no faster
/// than `slide` from where the previous keypose left it (from under the hip at the capture's
/// start).
class Stance {
 public:
  /// `floor`: the ankles' height (ground frame, z up, dancer units) when the feet are flat on
  /// the floor; `leg_length` the dancer's.
  Stance(double floor, double leg_length, const StanceLimits& limits);

  /// The feet for NAO of the keypose at time `t` (s, after the previous call's): the dancer's
  /// ankles (ground frame) from the hips (the thigh joints), with the body frame `R_GB` (leaning
  /// at most `tilt`) and the heading frame `R_GH` (x forward, y left, z up).
  DancerFeet Place(double t, const Eigen::Vector3d& left_hip, const Eigen::Vector3d& right_hip,
                   const Eigen::Vector3d& left_ankle, const Eigen::Vector3d& right_ankle,
                   const Eigen::Matrix3d& R_GB, const Eigen::Matrix3d& R_GH);

 private:
  double floor_, leg_length_;
  StanceLimits limits_;
  double time_ = 0.0;
  Eigen::Vector2d offset_[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
};

/// The dancer's body frame `R_GB` in the ground frame, leaning at most `max_tilt` rad from
/// upright: the turn about z kept, the tip of z scaled down.
Eigen::Matrix3d LimitTilt(const Eigen::Matrix3d& R_GB, double max_tilt);

}  // namespace odori::observe
