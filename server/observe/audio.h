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

/// Reads WAV, FLAC or OGG (libsndfile), mixing channels down to mono. Error naming the file for
/// an unreadable or unknown format, no samples, or silence (nothing to find a beat in).
Result<Audio> LoadAudio(const std::filesystem::path& path);

/// Writes 16-bit PCM WAV (test material, exported clicks).
Result<void> SaveWav(const std::filesystem::path& path, const Audio& audio);

}  // namespace odori::observe
