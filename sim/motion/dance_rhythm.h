#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/motion/joint_trajectory.h"

// How a motion fits its music and the ground, as dance-generation research measures it: the
// beat alignment score (kinematic beats against music beats) and foot skating. Pure functions
// of sampled motion; they say nothing about balance and never feed fitness.
namespace odori::motion {

/// Kinematic beats: where the joints pause, as local minima of their speed.
struct KinematicBeatOptions {
  /// s: standard deviation of the Gaussian that smooths the speed first (0: none).
  double smoothing = 0.03;
  /// A minimum counts when the speed rises on both sides by at least this fraction of the
  /// largest speed (its prominence), so that ripples within one move are not beats.
  double min_prominence = 0.1;
  /// q rows whose speed counts (empty: all).
  std::vector<int> rows;
};

/// The joints' speed at every sample (rad/s): the norm over `rows` of the central difference
/// (one-sided at the ends). Empty for a trajectory without samples.
std::vector<double> JointSpeeds(const JointTrajectory& trajectory,
                                const std::vector<int>& rows = {});

/// Times (s) of the kinematic beats of a trajectory: samples where the smoothed joint speed is
/// a local minimum (the middle of a flat run) with the prominence asked for. The first and the
/// last sample are beats when the speed rises from them: a routine starts and ends at rest,
/// which is a pause like any other.
std::vector<double> KinematicBeats(const JointTrajectory& trajectory,
                                   const KinematicBeatOptions& options = {});

/// The spread of the alignment Gaussian: 0.1 s, the 3 frames at 30 fps of the dance-generation
/// literature (AIST++, Bailando).
inline constexpr double kBeatAlignmentSigma = 0.1;

/// Beat alignment score: the mean over music beats of exp(-d^2 / (2 sigma^2)), d the distance
/// from the beat to the nearest kinematic beat. In [0, 1]; 0 without kinematic beats; NaN
/// without music beats (nothing to align to). Precondition: sigma > 0.
double BeatAlignmentScore(const std::vector<double>& music_beats,
                          const std::vector<double>& kinematic_beats,
                          double sigma = kBeatAlignmentSigma);

/// One foot's sole over time: positions (m, world) and whether it touches the ground.
struct FootTrack {
  std::string name;
  std::vector<double> time;
  std::vector<Eigen::Vector3d> p_W;
  std::vector<bool> contact;
};

/// A foot slides when its horizontal speed while in contact exceeds this (m/s).
inline constexpr double kFootSlideSpeed = 0.02;

struct FootSkating {
  long contact_samples = 0;      ///< samples in contact at both ends of their interval
  long sliding_samples = 0;      ///< of those, horizontal speed above the threshold
  double fraction = 0.0;         ///< sliding / contact (0 without contact)
  double max_slide_speed = 0.0;  ///< largest horizontal speed in contact (m/s)
};

/// Foot skating over every foot: each interval between consecutive samples where the foot is in
/// contact at both ends counts once, and slides when its horizontal speed is above
/// `slide_speed`. Tracks whose sizes disagree count only their common prefix.
FootSkating MeasureFootSkating(const std::vector<FootTrack>& feet,
                               double slide_speed = kFootSlideSpeed);

}  // namespace odori::motion
