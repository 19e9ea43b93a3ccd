#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/result.h"
#include "renders/media_file.h"
#include "sim/robot/keypose.h"

namespace odori::app {

/// How a routine's keyposes are put on music: a tempo, beat times from a file, or the beats of
/// the music itself (tracked); and the music a video then carries.
struct MusicTimingArgs {
  double bpm = 0;
  std::string beats;  // a file of beat times (s)
  int beats_per_step = 1;
  std::string music;  // .wav, .flac, .ogg, .mp3
};

/// --bpm, --beats, --beats-per-step and --music (with `music_help` saying what it is for).
void AddMusicTimingOptions(CLI::App* cmd, MusicTimingArgs* a, const std::string& music_help);

/// What retiming did, and the music as the video's sound: it plays from the first keypose's
/// beat, so that the video's first frame (the first keypose) is on that beat.
struct MusicTiming {
  std::optional<renders::Soundtrack> sound;
  std::string summary;  // one line for the command's output; empty when nothing was retimed
};

/// Retimes `keyposes` in place: onto --beats (times in the music) when given, else onto the
/// beats tracked in --music, else onto --bpm; unchanged without any. Errors name the option.
Result<MusicTiming> RetimeToMusic(const MusicTimingArgs& a, std::vector<robot::Keypose>* keyposes);

/// Beat times (s) from a text file: numbers separated by spaces, commas or newlines; '#' starts
/// a comment. The Error names the line of a word that is not a number.
Result<std::vector<double>> ReadBeats(const std::string& path);

}  // namespace odori::app
