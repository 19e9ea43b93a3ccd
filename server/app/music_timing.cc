// Keyposes on a tempo, on beat times, or on a song's own beats; the song as a video's sound.
#include "server/app/music_timing.h"

#include <cmath>

#include "common/text.h"
#include "server/observe/audio.h"
#include "server/observe/beat_tracker.h"

namespace odori::app {

void AddMusicTimingOptions(CLI::App* cmd, MusicTimingArgs* a, const std::string& music_help) {
  auto* bpm =
      cmd->add_option("--bpm", a->bpm, "retime the keyposes to this tempo (beats per minute)")
          ->check(CLI::Range(1.0, 400.0));
  cmd->add_option("--beats", a->beats,
                  "retime the keyposes onto the beat times in this file (s; with --music, times "
                  "in the music)")
      ->excludes(bpm);
  cmd->add_option("--beats-per-step", a->beats_per_step, "beats between keyposes")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--music", a->music, music_help)->excludes(bpm);
}

Result<MusicTiming> ReadMusicTiming(const MusicTimingArgs& a) {
  MusicTiming out;
  out.timing.bpm = a.bpm;
  out.timing.beats_per_step = a.beats_per_step;
  if (a.bpm > 0) out.summary = "keyposes at " + FormatNumber(a.bpm) + " BPM";
  if (!a.music.empty()) {
    auto loaded = observe::LoadAudio(a.music);
    if (!loaded.ok()) return Fail("--music " + a.music, loaded.error().ToString());
    if (a.beats.empty()) {
      auto beats = observe::TrackBeats(*loaded);
      if (!beats.ok()) return Fail("--music " + a.music, beats.error().ToString());
      out.timing.beats = beats->times;
      out.timing.beats_source = a.music;
      out.timing.beats_from_music = true;
      out.summary = "keyposes on the beats of " + a.music + " (" +
                    FormatNumber(std::round(beats->bpm * 10) / 10) + " BPM, " +
                    std::to_string(beats->times.size()) + " beats)";
    }
    renders::Soundtrack sound;
    sound.rate = loaded->rate;
    sound.samples = std::move(loaded->samples);
    out.music = std::move(sound);
  }
  if (!a.beats.empty()) {
    ODORI_ASSIGN_OR_RETURN(beats, ReadBeats(a.beats));
    out.timing.beats = std::move(beats);
    out.timing.beats_source = a.beats;
    out.summary = "keyposes on the beats of " + a.beats;
  }
  return out;
}

const renders::Soundtrack* SoundFrom(MusicTiming* timing,
                                     const std::vector<robot::Keypose>& keyposes) {
  if (!timing->music) return nullptr;
  timing->music->start = keyposes.empty() ? 0.0 : keyposes.front().time;
  return &*timing->music;
}

}  // namespace odori::app
