#pragma once

#include <vector>

#include "common/result.h"
#include "server/observe/audio.h"

namespace odori::observe {

/// How the rhythm is found (second paper, V-A-2).
struct BeatOptions {
  double hop = 0.01;      ///< s between spectral frames
  int window = 2048;      ///< samples per frame (Hann), a power of two
  double min_bpm = 60.0;  ///< tempi considered
  double max_bpm = 200.0;
  double preferred_bpm = 110.0;  ///< the autocorrelation is weighted towards it (octave errors)
  double search = 0.12;          ///< fraction of the interval searched around each expected beat
};

struct Beats {
  double bpm = 0.0;           ///< from the average interval
  double interval = 0.0;      ///< s
  std::vector<double> times;  ///< s
  std::vector<double> onset;  ///< D(t) per frame
  double hop = 0.0;           ///< s per onset frame
};

/// The onset components d(t, f) of Eq. 6 with PrevPow of Eq. 7 from the power spectrogram, their
/// total D(t), the average beat interval from the autocorrelation of D(t), the beat phase from
/// the cross-correlation with a pulse train of that interval, and each beat refined by a local
/// search around where the previous one predicts it (absorbing slight tempo changes).
/// Error if the audio is shorter than four beats at the slowest tempo or has no onsets.
Result<Beats> TrackBeats(const Audio& audio, const BeatOptions& options = {});

/// The beat train of a novelty curve (D(t) for music, how still the body is for motion; peak 1)
/// sampled every `hop` s with an average interval of `lag` samples: the phase from a pulse train
/// over five beats in the middle anchored on the strongest novelty near it, then each beat
/// searched for within `search_share` of an interval (e.g. 0.12) around where the previous one
/// predicts it, forwards and backwards from there, the interval following the beats found (a
/// beat where nothing stands out stays where it was predicted). Beat times are shifted by
/// `latency` s. Empty for an empty curve or a lag under one sample.
std::vector<double> FollowBeats(const std::vector<double>& novelty, double hop, double lag,
                                double latency, double search_share);

/// F-measure of detected beats against reference beats, each matched at most once within
/// +/- tolerance (s).
double BeatFMeasure(const std::vector<double>& detected, const std::vector<double>& reference,
                    double tolerance = 0.07);

}  // namespace odori::observe
