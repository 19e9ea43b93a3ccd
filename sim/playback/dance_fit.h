#pragma once

#include <string>
#include <vector>

#include "sim/motion/dance_rhythm.h"
#include "sim/playback/playback.h"
#include "sim/playback/routine_plan.h"

namespace odori::playback {

struct DanceFitOptions {
  motion::KinematicBeatOptions beats;            ///< kinematic beats of the plan
  double sigma = motion::kBeatAlignmentSigma;    ///< s
  double slide_speed = motion::kFootSlideSpeed;  ///< m/s
};

/// How a played routine fits its music and the ground: reported beside balance and human
/// scores, never part of fitness.
struct DanceFit {
  std::string beats_from;               ///< "beats" (a file), "music" (tracked in it), "tempo" or "steps" (its own keyposes)
  std::vector<double> music_beats;      ///< s, those within the motion
  std::vector<double> kinematic_beats;  ///< s, of the planned trajectory (every joint)
  double beat_alignment = 0.0;          ///< mean over music beats; NaN without any
  double sigma = motion::kBeatAlignmentSigma;
  motion::FootSkating skating;  ///< in Bullet, up to a fall
  double slide_speed = motion::kFootSlideSpeed;
};

/// Beats of a steady tempo from t0 to end (s). Precondition: bpm > 0.
std::vector<double> TempoBeats(double t0, double end, double bpm);

/// Kinematic beats of the plan's trajectory against `music_beats` (kept within the trajectory's
/// span, a hair beyond its ends included) and foot skating of the feet Bullet recorded in
/// `report.series` (feet named `foot_names`, Play's order), up to a fall.
DanceFit MeasureDanceFit(const RoutinePlan& plan, const PlaybackReport& report,
                         const std::vector<std::string>& foot_names,
                         std::vector<double> music_beats, std::string beats_from,
                         const DanceFitOptions& options = {});

}  // namespace odori::playback
