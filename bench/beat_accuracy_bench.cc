// Beat tracking accuracy next to aubio: synthetic music with known beats (clicks, and a small
// band, steady and drifting in tempo) written as WAV files, tracked by odori (the second
// paper's method) and by aubio's `aubiotrack` (Debian aubio-tools) on the same files, scored by
// the F-measure with a +/-70 ms window. Target: odori at least as good as aubio on every file.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/observe/audio.h"
#include "server/observe/beat_tracker.h"
#include "tests/server/observe/synthetic_audio.h"

namespace {

using odori::observe::testing::Rhythm;

struct Piece {
  std::string name;
  Rhythm rhythm;
};

// aubiotrack's beats for a file (seconds, one per line), or nullopt if it cannot run.
std::optional<std::vector<double>> Aubio(const std::filesystem::path& wav) {
  const std::string command = "aubiotrack -i '" + wav.string() + "' 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return std::nullopt;
  std::vector<double> beats;
  double t = 0;
  while (std::fscanf(pipe.get(), "%lf", &t) == 1) beats.push_back(t);
  if (pclose(pipe.release()) != 0) return std::nullopt;
  return beats;
}

}  // namespace

int main() {
  namespace testing = odori::observe::testing;
  constexpr int kRate = 44100;
  constexpr double kSeconds = 30.0;
  std::vector<Piece> pieces;
  pieces.push_back({"clicks 120 BPM", testing::Clicks(120, 120, kSeconds, kRate)});
  pieces.push_back({"clicks 96->110 BPM", testing::Clicks(96, 110, kSeconds, kRate)});
  pieces.push_back({"clicks 150->132 BPM", testing::Clicks(150, 132, kSeconds, kRate)});
  pieces.push_back({"band 90 BPM", testing::Band(90, kSeconds, kRate)});
  pieces.push_back({"band 112 BPM", testing::Band(112, kSeconds, kRate)});
  pieces.push_back({"band 140 BPM", testing::Band(140, kSeconds, kRate)});
  pieces.push_back({"band 100->124 BPM", testing::DriftingBand(100, 124, kSeconds, kRate)});
  pieces.push_back({"band 128->108 BPM", testing::DriftingBand(128, 108, kSeconds, kRate)});

  char pattern[] = "/tmp/odori-beats-XXXXXX";
  if (!mkdtemp(pattern)) {
    std::perror("mkdtemp");
    return 1;
  }
  const std::filesystem::path dir = pattern;
  std::printf("beat tracking, F-measure within +/-70 ms of the known beats (%g s each, %d Hz WAV)\n",
              kSeconds, kRate);
  std::printf("%-20s %8s %8s %10s %10s %10s\n", "music", "odori", "aubio", "odori BPM",
              "odori ms", "aubio ms");
  bool aubio_ran = true, at_least_as_good = true;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Piece& p = pieces[i];
    const auto wav = dir / ("piece" + std::to_string(i) + ".wav");
    if (auto w = odori::observe::SaveWav(wav, p.rhythm.audio); !w.ok()) {
      std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
      return 1;
    }
    auto start = std::chrono::steady_clock::now();
    auto audio = odori::observe::LoadAudio(wav);
    auto beats = audio.ok() ? odori::observe::TrackBeats(*audio)
                            : odori::Result<odori::observe::Beats>(audio.error());
    const double ours_ms = std::chrono::duration<double, std::milli>(
                               std::chrono::steady_clock::now() - start)
                               .count();
    const double ours = beats.ok() ? odori::observe::BeatFMeasure(beats->times, p.rhythm.beats) : 0;
    start = std::chrono::steady_clock::now();
    const auto theirs_beats = Aubio(wav);
    const double theirs_ms = std::chrono::duration<double, std::milli>(
                                 std::chrono::steady_clock::now() - start)
                                 .count();
    if (!theirs_beats) aubio_ran = false;
    const double theirs =
        theirs_beats ? odori::observe::BeatFMeasure(*theirs_beats, p.rhythm.beats) : 0.0;
    if (theirs_beats && ours < theirs) at_least_as_good = false;
    std::printf("%-20s %8.3f %8s %10.1f %10.0f %10s\n", p.name.c_str(), ours,
                theirs_beats ? std::to_string(theirs).substr(0, 5).c_str() : "n/a",
                beats.ok() ? beats->bpm : 0.0, ours_ms,
                theirs_beats ? std::to_string(static_cast<int>(theirs_ms)).c_str() : "n/a");
  }
  std::filesystem::remove_all(dir);
  if (!aubio_ran) {
    std::printf("aubiotrack did not run (install aubio-tools): no comparison\n");
    return 0;
  }
  std::printf("target: odori's F-measure >= aubio's on every file: %s\n",
              at_least_as_good ? "met" : "NOT met");
  return 0;
}
