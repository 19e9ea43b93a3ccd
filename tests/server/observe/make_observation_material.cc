// Writes the observation test material to a folder: the synthetic dancer (dancer.bvh: pauses on
// six beats, a squat, a left step), its music (clicks.wav, 120 BPM; band.wav and band.mp3, a
// small band at 120 BPM), music it did not dance to (offbeat.wav: the same clicks half a beat
// later), silence (silent.wav) and the beats it was made with (beats.txt).
// Usage: make_observation_material <folder>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/server/observe/synthetic_audio.h"
#include "tests/server/observe/synthetic_dancer.h"

int main(int argc, char** argv) {
  using namespace odori::observe;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <folder>\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const testing::DancerScript script{{1.75, 3.75, 5.25, 7.25, 8.75, 10.75}, 12.0, 120.0, 3, 1};
  std::ofstream(dir / "dancer.bvh") << testing::DancerBvh(script);
  const testing::Rhythm clicks = testing::Clicks(120, 120, 12.0);
  const testing::Rhythm offbeat = testing::Clicks(120, 120, 12.0, 22050, 0.5);
  const testing::Rhythm band = testing::Band(120, 12.0);
  Audio silent;
  silent.rate = 22050;
  silent.samples.assign(22050 * 4, 0.0f);
  for (const auto& [name, audio] :
       {std::pair<const char*, const Audio*>{"clicks.wav", &clicks.audio},
        {"offbeat.wav", &offbeat.audio},
        {"band.wav", &band.audio},
        {"silent.wav", &silent}}) {
    if (auto w = SaveWav(dir / name, *audio); !w.ok()) {
      std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
      return 1;
    }
  }
  if (auto w = SaveMp3(dir / "band.mp3", band.audio); !w.ok()) {
    std::fprintf(stderr, "%s\n", w.error().ToString().c_str());
    return 1;
  }
  std::ofstream beats(dir / "beats.txt");
  for (double t : clicks.beats) beats << t << "\n";
  return 0;
}
