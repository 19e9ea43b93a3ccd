// Keyposes on a tempo, on beat times, or on a song's own beats; the song as a video's sound.
#include "server/app/music_timing.h"

#include <cmath>
#include <sstream>

#include "common/file_io.h"
#include "common/text.h"
#include "server/observe/audio.h"
#include "server/observe/beat_tracker.h"
#include "sim/motion/retime.h"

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

Result<std::vector<double>> ReadBeats(const std::string& path) {
  ODORI_ASSIGN_OR_RETURN(text, ReadTextFile(path, "beats file"));
  std::vector<double> beats;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    line = line.substr(0, line.find('#'));
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream words(line);
    std::string word;
    while (words >> word) {
      std::size_t used = 0;
      double t = 0;
      try {
        t = std::stod(word, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != word.size())
        return Fail(path + ":" + std::to_string(number), "'" + word + "' is not a time in seconds");
      beats.push_back(t);
    }
  }
  if (beats.empty()) return Fail(path, "has no beat times");
  return beats;
}

Result<MusicTiming> RetimeToMusic(const MusicTimingArgs& a, std::vector<robot::Keypose>* keyposes) {
  MusicTiming timing;
  std::vector<double> times;
  for (const robot::Keypose& k : *keyposes) times.push_back(k.time);
  Result<std::vector<double>> retimed = times;
  std::optional<observe::Audio> music;
  if (!a.music.empty()) {
    auto loaded = observe::LoadAudio(a.music);
    if (!loaded.ok()) return Fail("--music " + a.music, loaded.error().ToString());
    music = std::move(*loaded);
  }
  if (!a.beats.empty()) {
    ODORI_ASSIGN_OR_RETURN(beats, ReadBeats(a.beats));
    retimed = motion::RetimeToBeats(times, beats, a.beats_per_step);
    if (!retimed.ok()) return Fail("--beats " + a.beats, retimed.error().ToString());
    timing.summary = "keyposes on the beats of " + a.beats;
  } else if (music) {
    auto beats = observe::TrackBeats(*music);
    if (!beats.ok()) return Fail("--music " + a.music, beats.error().ToString());
    retimed = motion::RetimeToBeats(times, beats->times, a.beats_per_step);
    if (!retimed.ok())
      return Fail("--music " + a.music,
                  "its beats do not hold the routine: " + retimed.error().ToString());
    timing.summary = "keyposes on the beats of " + a.music + " (" +
                     FormatNumber(std::round(beats->bpm * 10) / 10) + " BPM, " +
                     std::to_string(beats->times.size()) + " beats)";
  } else if (a.bpm > 0) {
    retimed = motion::RetimeToTempo(times, a.bpm, a.beats_per_step);
    if (!retimed.ok()) return Fail("--bpm", retimed.error().ToString());
    timing.summary = "keyposes at " + FormatNumber(a.bpm) + " BPM";
  }
  for (std::size_t k = 0; k < keyposes->size(); ++k) (*keyposes)[k].time = (*retimed)[k];
  if (music) {
    renders::Soundtrack sound;
    sound.rate = music->rate;
    sound.samples = std::move(music->samples);
    sound.start = keyposes->empty() ? 0.0 : keyposes->front().time;
    timing.sound = std::move(sound);
  }
  return timing;
}

}  // namespace odori::app
