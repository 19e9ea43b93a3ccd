// The only file that sees libsndfile.
#include "server/observe/audio.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace odori::observe {
namespace {

struct FileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};

}  // namespace

Result<Audio> LoadAudio(const std::filesystem::path& path) {
  const std::string file = path.string();
  SF_INFO info{};
  std::unique_ptr<SNDFILE, FileCloser> f(sf_open(file.c_str(), SFM_READ, &info));
  if (!f) return Error{file, std::string("cannot read audio: ") + sf_strerror(nullptr)};
  if (info.frames <= 0 || info.channels <= 0 || info.samplerate <= 0)
    return Error{file, "has no audio samples"};
  if (info.frames > static_cast<sf_count_t>(info.samplerate) * 60 * 60)
    return Error{file, "is longer than an hour"};
  std::vector<float> interleaved(static_cast<std::size_t>(info.frames * info.channels));
  const sf_count_t read = sf_readf_float(f.get(), interleaved.data(), info.frames);
  if (read <= 0) return Error{file, "has no audio samples"};
  Audio out;
  out.rate = info.samplerate;
  out.samples.resize(static_cast<std::size_t>(read));
  for (sf_count_t i = 0; i < read; ++i) {
    float sum = 0;
    for (int c = 0; c < info.channels; ++c)
      sum += interleaved[static_cast<std::size_t>(i * info.channels + c)];
    out.samples[static_cast<std::size_t>(i)] = sum / static_cast<float>(info.channels);
  }
  float peak = 0;
  for (float s : out.samples) peak = std::max(peak, std::abs(s));
  if (peak < 1e-4f) return Error{file, "is silent: no beat to find"};
  return out;
}

Result<void> SaveWav(const std::filesystem::path& path, const Audio& audio) {
  const std::string file = path.string();
  SF_INFO info{};
  info.samplerate = audio.rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  std::unique_ptr<SNDFILE, FileCloser> f(sf_open(file.c_str(), SFM_WRITE, &info));
  if (!f) return Error{file, std::string("cannot write audio: ") + sf_strerror(nullptr)};
  const auto n = static_cast<sf_count_t>(audio.samples.size());
  if (sf_writef_float(f.get(), audio.samples.data(), n) != n)
    return Error{file, std::string("cannot write audio: ") + sf_strerror(f.get())};
  return {};
}

}  // namespace odori::observe
