#include "server/observe/rhythm.h"

#include <algorithm>
#include <cmath>

namespace odori::observe {
namespace {

// How many of the times have a beat within the window.
std::size_t OnBeats(const std::vector<double>& times, const std::vector<double>& beats,
                    double window) {
  return static_cast<std::size_t>(std::count_if(times.begin(), times.end(), [&](double t) {
    return std::any_of(beats.begin(), beats.end(),
                       [&](double b) { return std::abs(b - t) <= window; });
  }));
}

// Fills every stretch longer than max_gap without a keypose, from start to end: with the beat
// whose pause is deepest where a keypose splits it into parts no longer than max_gap (where
// none can, max_gap from its start, else half that), while one there dips deep enough. Returns
// the beats added.
std::vector<double> FillGaps(const Beats& beats, double duration, const RhythmOptions& o,
                             std::vector<double>* keyposes) {
  std::vector<double> added;
  auto depth = [&](double t) {
    // The pause curve's highest within the window of the beat.
    const auto lo = static_cast<std::ptrdiff_t>(std::floor((t - o.window) / beats.hop));
    const auto hi = static_cast<std::ptrdiff_t>(std::ceil((t + o.window) / beats.hop));
    double best = 0.0;
    for (std::ptrdiff_t f = std::max<std::ptrdiff_t>(lo, 0);
         f <= hi && f < static_cast<std::ptrdiff_t>(beats.onset.size()); ++f)
      best = std::max(best, beats.onset[static_cast<std::size_t>(f)]);
    return best;
  };
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<double> edges = {0.0};
    edges.insert(edges.end(), keyposes->begin(), keyposes->end());
    edges.push_back(duration);
    for (std::size_t g = 0; g + 1 < edges.size() && !changed; ++g) {
      const double a = edges[g], b = edges[g + 1];
      if (b - a <= o.max_gap) continue;
      const double from = b - a <= 2 * o.max_gap ? b - o.max_gap : a + 0.5 * o.max_gap;
      const double to = a + o.max_gap;
      double best_beat = -1.0, best_depth = o.fill_depth;
      for (double beat : beats.times) {
        if (beat < from || beat > to || beat <= a + o.window || beat >= b - o.window) continue;
        if (const double d = depth(beat); d > best_depth || (best_beat < 0 && d == best_depth)) {
          best_depth = d;
          best_beat = beat;
        }
      }
      if (best_beat < 0) continue;
      keyposes->insert(std::upper_bound(keyposes->begin(), keyposes->end(), best_beat), best_beat);
      added.push_back(best_beat);
      changed = true;
    }
  }
  std::sort(added.begin(), added.end());
  return added;
}

}  // namespace

const char* RhythmSourceName(RhythmSource source) {
  return source == RhythmSource::kMusic ? "music" : "motion";
}

Result<RhythmChoice> ChooseRhythm(const KeyposeDetection& detection, double frame_time,
                                  const Beats* music, const RhythmOptions& o) {
  if (detection.candidates.empty()) return Error{"keyposes", "no speed sequence to pause in"};
  RhythmChoice r;
  auto motion = TrackMotionBeats(detection.speeds, frame_time, o.motion);
  std::vector<double> on_motion;
  if (motion.ok()) {
    r.motion = std::move(*motion);
    on_motion = KeyposesOnBeats(detection, r.motion->times);
    r.pauses = on_motion.size();
  } else {
    r.no_motion_rhythm = motion.error().ToString();
  }
  const double duration =
      frame_time *
      static_cast<double>(std::max<std::size_t>(detection.speeds.front().size(), 1) - 1);
  if (!music) {
    if (!r.motion) return motion.error();
    r.source = RhythmSource::kMotion;
    r.keyposes = std::move(on_motion);
    r.filled = FillGaps(*r.motion, duration, o, &r.keyposes);
    return r;
  }

  // With music: followed when the dancer's pauses fell on its beats clearly more often than
  // chance would put them there.
  r.music = *music;
  std::vector<double> on_music = KeyposesOnBeats(detection, music->times);
  r.pauses_on_music = OnBeats(on_motion, music->times, o.window);
  r.chance = music->interval > 0 ? std::min(1.0, 2 * o.window / music->interval) : 1.0;
  r.needed = r.chance + o.follow * (1 - r.chance);
  r.fits = r.pauses == 0 || static_cast<double>(r.pauses_on_music) >=
                                r.needed * static_cast<double>(r.pauses) - 1e-9;
  r.source = RhythmSource::kMusic;
  r.keyposes = on_music;
  if (!(r.fits && !on_music.empty()) && r.motion) {
    std::vector<double> filled = FillGaps(*r.motion, duration, o, &on_motion);
    if (!on_motion.empty()) {
      r.source = RhythmSource::kMotion;
      r.keyposes = std::move(on_motion);
      r.filled = std::move(filled);
    }
  }
  return r;
}

}  // namespace odori::observe
