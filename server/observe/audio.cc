// The only file that sees libsndfile.
#include "server/observe/audio.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace odori::observe {
namespace {

struct FileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};

Result<void> Save(const std::filesystem::path& path, const Audio& audio, int format) {
  const std::string file = path.string();
  SF_INFO info{};
  info.samplerate = audio.rate;
  info.channels = 1;
  info.format = format;
  std::unique_ptr<SNDFILE, FileCloser> f(sf_open(file.c_str(), SFM_WRITE, &info));
  if (!f) return Error{file, std::string("cannot write audio: ") + sf_strerror(nullptr)};
  const auto n = static_cast<sf_count_t>(audio.samples.size());
  if (sf_writef_float(f.get(), audio.samples.data(), n) != n)
    return Error{file, std::string("cannot write audio: ") + sf_strerror(f.get())};
  return {};
}

}  // namespace

Result<Audio> LoadAudio(const std::filesystem::path& path) {
  const std::string file = path.string();
  SF_INFO info{};
  std::unique_ptr<SNDFILE, FileCloser> f(sf_open(file.c_str(), SFM_READ, &info));
  if (!f)
    return Error{file,
                 std::string("cannot read audio (WAV, FLAC, OGG or MP3): ") + sf_strerror(nullptr)};
  if (info.channels <= 0 || info.samplerate <= 0) return Error{file, "has no audio samples"};
  // Read to the end in blocks: an MPEG stream's frame count is only an estimate.
  constexpr sf_count_t kBlock = 1 << 15;
  const auto hour = static_cast<std::size_t>(info.samplerate) * 60 * 60;
  std::vector<float> block(static_cast<std::size_t>(kBlock * info.channels));
  Audio out;
  out.rate = info.samplerate;
  if (info.frames > 0 && static_cast<std::size_t>(info.frames) <= hour)
    out.samples.reserve(static_cast<std::size_t>(info.frames));
  for (sf_count_t read; (read = sf_readf_float(f.get(), block.data(), kBlock)) > 0;) {
    for (sf_count_t i = 0; i < read; ++i) {
      float sum = 0;
      for (int c = 0; c < info.channels; ++c)
        sum += block[static_cast<std::size_t>(i * info.channels + c)];
      out.samples.push_back(sum / static_cast<float>(info.channels));
    }
    if (out.samples.size() > hour) return Error{file, "is longer than an hour"};
  }
  if (out.samples.empty()) return Error{file, "has no audio samples"};
  float peak = 0;
  for (float s : out.samples) peak = std::max(peak, std::abs(s));
  if (peak < 1e-4f) return Error{file, "is silent: no beat to find"};
  return out;
}

Result<void> SaveWav(const std::filesystem::path& path, const Audio& audio) {
  return Save(path, audio, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
}

Result<void> SaveMp3(const std::filesystem::path& path, const Audio& audio) {
  return Save(path, audio, SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III);
}

}  // namespace odori::observe
