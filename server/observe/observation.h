#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/observe/audio.h"
#include "server/observe/beat_tracker.h"
#include "server/observe/bvh.h"
#include "server/observe/keyposes.h"
#include "server/observe/leg_retarget.h"
#include "server/observe/leg_tasks.h"
#include "server/observe/retarget.h"
#include "server/observe/rhythm.h"
#include "sim/robot/coupling_limits.h"
#include "sim/robot/robot_model.h"

namespace odori::observe {

/// How a capture and its music are read.
struct ObserveOptions {
  BeatOptions beats;
  RhythmOptions rhythm;     ///< the motion's own rhythm; its window is the keyposes' window
  KeyposeOptions keyposes;  ///< hands, feet and the centre of mass come from the skeleton map
  LegTaskOptions legs;      ///< thresholds for a dancer whose leg is `dancer_leg_length` long
  StanceLimits stance;      ///< how far NAO's feet may stray in a keypose
  /// role -> joint for any roles; the rest are found by their names, then by the skeleton's shape
  std::map<std::string, std::string> skeleton_table;
  /// m: the capture is scaled so that the dancer's hip-to-ankle length at rest is this, whatever
  /// its units, before the leg tasks' thresholds apply.
  double dancer_leg_length = 0.85;
};

/// One keypose, as NAO takes it.
struct ObservedKeypose {
  double time = 0.0;  ///< s: its beat
  int beat = -1;      ///< index into the beats
  Eigen::Index frame = 0;
  std::size_t leg_task = 0;  ///< index into the leg tasks: the task its legs come from
  Eigen::VectorXd q;         ///< head and arms retargeted, legs from the task model by IK
  double leg_error = 0.0;    ///< m: how far NAO's worse ankle is from where it should be
};

/// What watching a dancer gave.
struct Observation {
  SkeletonMap skeleton;
  Beats beats;          ///< the beats the keyposes are on: the music's or the motion's own
  RhythmChoice rhythm;  ///< whose they are and why, with both rhythms when there are two
  KeyposeDetection detection;
  std::vector<LegTask> leg_tasks;  ///< times in s, lengths in metres (see dancer_leg_length)
  std::vector<ObservedKeypose> keyposes;
  RetargetReport retarget;  ///< over every frame of the capture
  double frame_time = 0.0;
  Eigen::Index frames = 0;
};

/// The second paper's learning from observation: the music's beats (V-A-2), the capture's brief
/// pauses combined with them into keyposes (V-A-1, V-A-3), the leg tasks (IV), and each keypose
/// on NAO: head and arms retargeted from bone directions, legs solved by inverse kinematics for
/// the feet the leg task model rebuilds, all within the limits and the coupling tables. When the
/// dancer's pauses do not fall on the music's beats, the keyposes are on the motion's own rhythm
/// instead (ChooseRhythm).
/// Errors: a skeleton that cannot be mapped, music without beats, or no keypose at all.
Result<Observation> Observe(const BvhMotion& motion, const Audio& music,
                            const robot::RobotModel& nao, const robot::CouplingLimits& couplings,
                            const ObserveOptions& options = {});

/// The same without music: the keyposes are on the motion's own rhythm (TrackMotionBeats).
/// Errors also when the motion has no rhythm (too short, never slowing down).
Result<Observation> Observe(const BvhMotion& motion, const robot::RobotModel& nao,
                            const robot::CouplingLimits& couplings,
                            const ObserveOptions& options = {});

}  // namespace odori::observe
