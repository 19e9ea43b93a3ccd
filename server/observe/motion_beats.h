#pragma once

#include <vector>

#include "common/result.h"
#include "server/observe/beat_tracker.h"

namespace odori::observe {

/// How the motion's own rhythm is found.
struct MotionBeatOptions {
  double min_bpm = 60.0;  ///< tempi considered, as for music
  double max_bpm = 200.0;
  double preferred_bpm = 110.0;  ///< the comb filter is weighted towards it (octave errors)
  double search = 0.2;           ///< share of the interval searched around each expected beat
  double smoothing = 0.05;       ///< s: the body's speed is averaged over this (capture jitter)
  double level = 1.0;            ///< s: a pause is a dip under the body's mean speed over this
  double pulse = 0.04;           ///< s: sigma of each speed minimum's pulse in the pause curve
  double window = 8.0;           ///< s: the comb filter's window, short for a drifting tempo
};

/// The whole body's speed per frame, in typical speeds: each sequence's speed (hands, feet,
/// centre of mass) over its typical (95th-percentile) speed, summed, then averaged over
/// `smoothing` s. A sequence that hardly moves is divided by a tenth of the fastest one's typical
/// speed instead, so that a planted foot's jitter does not count as motion. Sequences are as
/// long as each other; empty input gives an empty result.
std::vector<double> BodySpeed(const std::vector<std::vector<double>>& speeds, double frame_time,
                              double smoothing);

/// The body's speed minima as a train of pulses, the curve the motion's beats lock to: at each
/// local minimum (a run of equal speeds counts at its middle) a Gaussian of `pulse` s whose
/// height is how deep the speed dips there, 1 - speed / level, the level being the mean speed
/// over the `level` s around it but never under the median speed (so that the middle of a long
/// hold dips fully), between 0 and 1. All zeros when the speed never dips.
std::vector<double> PauseCurve(const std::vector<double>& body_speed, double frame_time,
                               double level, double pulse);

/// The motion's own rhythm ("motion beats"), for a capture danced without its music: the pause
/// curve of the whole body's speed minima; its tempo from a comb filter (the curve's Fourier
/// magnitude at each tempo from min_bpm to max_bpm, in Hann windows of `window` s, summed over the
/// windows and weighted towards the preferred tempo by a log-Gaussian as the music's
/// autocorrelation is); then a beat train phase-locked to the pauses and allowed to drift, as music
/// beats are (FollowBeats). `speeds` are per sequence, per frame (`frame_time` s apart). The
/// result's `onset` is the pause curve and `hop` the frame time.
/// Error when the motion is shorter than four of the slowest intervals, or never slows down (its
/// speed never dips by a tenth of its level).
Result<Beats> TrackMotionBeats(const std::vector<std::vector<double>>& speeds, double frame_time,
                               const MotionBeatOptions& options = {});

}  // namespace odori::observe
