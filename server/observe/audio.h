#pragma once

#include <filesystem>
#include <vector>

#include "common/result.h"

namespace odori::observe {

/// Mono audio: samples in [-1, 1] at `rate` samples per second.
struct Audio {
  int rate = 0;
  std::vector<float> samples;
  [[nodiscard]] double duration() const {
    return rate > 0 ? static_cast<double>(samples.size()) / rate : 0.0;
  }
};

/// Reads WAV, FLAC, OGG or MP3 (libsndfile, which decodes MPEG audio with mpg123), mixing
/// channels down to mono. The file is read to its end whatever length it announces: an MP3
/// without a Xing or LAME frame announces only an estimate (without one, its encoder's delay of
/// some 50 ms is not taken off either). Error naming the file for an unreadable or unknown
/// format, no samples, more than an hour of them, or silence (nothing to find a beat in).
Result<Audio> LoadAudio(const std::filesystem::path& path);

/// Writes 16-bit PCM WAV (test material, exported clicks).
Result<void> SaveWav(const std::filesystem::path& path, const Audio& audio);

/// Writes MPEG Layer III (libsndfile through LAME) at a sample rate MPEG has (8 to 48 kHz):
/// test material. Error naming the file when it cannot be written.
Result<void> SaveMp3(const std::filesystem::path& path, const Audio& audio);

}  // namespace odori::observe
