#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "server/observe/beat_tracker.h"
#include "server/observe/keyposes.h"
#include "server/observe/motion_beats.h"

namespace odori::observe {

/// Whose beats the keyposes are on.
enum class RhythmSource { kMusic, kMotion };

/// "music" or "motion".
const char* RhythmSourceName(RhythmSource source);

/// How the rhythm is chosen.
struct RhythmOptions {
  MotionBeatOptions motion;
  double window = 0.1;  ///< s: a pause this close to a music beat fell on it (Observe: V-A-3's)
  /// The music is followed when at least `follow` of the pauses that chance leaves over fell on
  /// its beats: a share of chance + follow (1 - chance), where chance = 2 window / interval is
  /// how many would by accident.
  double follow = 0.5;
  /// s: on the motion's own rhythm, a stretch longer than this without a keypose (from the
  /// capture's start to its end) gets one on the beat where the whole body comes nearest to a
  /// stop, among those that split it into parts no longer than this, if its speed dips by
  /// `fill_depth` there (the pause curve's height); again while one is too long. A dancer who
  /// glides rather than pausing still leaves something to learn.
  double max_gap = 4.0;
  double fill_depth = 0.2;
};

/// Which rhythm the keyposes are on, and why.
struct RhythmChoice {
  RhythmSource source = RhythmSource::kMotion;
  std::vector<double> keyposes;  ///< s: V-A-3 on the chosen beats (and the gaps filled)
  std::vector<double> filled;    ///< s: the keyposes that fill gaps (motion rhythm only)
  std::optional<Beats> music;    ///< the music's beats, when music was given
  std::optional<Beats> motion;   ///< the motion's own beats, when it has a rhythm
  std::string no_motion_rhythm;  ///< why it has none, when it has none
  /// Whole-body pauses: V-A-3 on the motion's own beats, so each pause is counted once.
  std::size_t pauses = 0;
  std::size_t pauses_on_music = 0;  ///< of them, within the window of a music beat
  double chance = 0.0;              ///< share of pauses that would fall on music beats by accident
  double needed = 0.0;              ///< share that had to, for the music to be followed
  bool fits = false;                ///< enough did (or there was no pause to count)
  /// The chosen beats: the music's or the motion's.
  [[nodiscard]] const Beats& beats() const {
    return source == RhythmSource::kMusic ? *music : *motion;
  }
};

/// The rhythm the keyposes go on. With music, the second paper's (V-A-3: each pause moved onto
/// the music's beats) unless the dancer did not dance to it: the whole-body pauses found on the
/// motion's own beats (TrackMotionBeats on the detection's speeds) are counted against the music's
/// beats, and when fewer than `needed` of them fell on one, or no keypose falls on the music's
/// beats at all, the keyposes are those on the motion's beats. Without music (`music` null), the
/// motion's own. On the motion's beats, gaps longer than `max_gap` are filled. The detection's
/// speeds are sampled every `frame_time` s.
/// Error when there is no music and the motion has no rhythm of its own (too short, never
/// slowing down).
Result<RhythmChoice> ChooseRhythm(const KeyposeDetection& detection, double frame_time,
                                  const Beats* music, const RhythmOptions& options = {});

}  // namespace odori::observe
