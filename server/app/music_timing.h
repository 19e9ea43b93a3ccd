#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/media_file.h"
#include "server/app/played_routine.h"
#include "sim/robot/keypose.h"

namespace odori::app {

/// How a routine's keyposes are put on music, as the command line says it: a tempo, beat times
/// from a file, or the beats of the music itself (tracked); and the music a video then carries.
struct MusicTimingArgs {
  double bpm = 0;
  std::string beats;  // a file of beat times (s)
  int beats_per_step = 1;
  std::string music;  // .wav, .flac, .ogg, .mp3
};

/// --bpm, --beats, --beats-per-step and --music (with `music_help` saying what it is for).
void AddMusicTimingOptions(CLI::App* cmd, MusicTimingArgs* a, const std::string& music_help);

/// The options read: the timing that retimes the keyposes (onto --beats when given, else onto
/// the beats tracked in --music, else onto --bpm), the music, and what was found.
struct MusicTiming {
  RoutineTiming timing;
  std::optional<renders::Soundtrack> music;  // its `start` set by SoundFrom
  std::string summary;  // one line for the command's output; empty when nothing is retimed
};
Result<MusicTiming> ReadMusicTiming(const MusicTimingArgs& a);

/// The music as the sound of a video whose first frame is the first of `keyposes` (retimed):
/// it plays from that keypose's beat. nullptr without music.
const renders::Soundtrack* SoundFrom(MusicTiming* timing,
                                     const std::vector<robot::Keypose>& keyposes);

}  // namespace odori::app
