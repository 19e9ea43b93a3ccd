#include "server/observe/audio.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "server/observe/beat_tracker.h"
#include "tests/server/observe/synthetic_audio.h"

namespace odori::observe {
namespace {

using testing::Clicks;

// A scratch folder, removed afterwards.
struct Folder {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("odori-audio-" + std::to_string(getpid()));
  Folder() { std::filesystem::create_directories(path); }
  ~Folder() { std::filesystem::remove_all(path); }
};

// The first sample louder than half full scale, or -1.
long FirstLoud(const Audio& a) {
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    if (std::abs(a.samples[i]) > 0.5f) return static_cast<long>(i);
  return -1;
}

TEST(AudioTest, WavRoundTripAndBadFiles) {
  const Folder dir;
  const auto r = Clicks(120, 120, 4.0);
  ASSERT_TRUE(SaveWav(dir.path / "clicks.wav", r.audio).ok());
  auto back = LoadAudio(dir.path / "clicks.wav");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->rate, r.audio.rate);
  EXPECT_EQ(back->samples.size(), r.audio.samples.size());
  EXPECT_NEAR(back->samples[static_cast<std::size_t>(0.25 * r.audio.rate) + 40],
              r.audio.samples[static_cast<std::size_t>(0.25 * r.audio.rate) + 40], 1e-3);
  Audio silence{22050, std::vector<float>(22050, 0.0f)};
  ASSERT_TRUE(SaveWav(dir.path / "silence.wav", silence).ok());
  auto quiet = LoadAudio(dir.path / "silence.wav");
  ASSERT_FALSE(quiet.ok());
  EXPECT_NE(quiet.error().message.find("silent"), std::string::npos);
  std::ofstream(dir.path / "noise.wav") << "not a RIFF file at all";
  auto junk = LoadAudio(dir.path / "noise.wav");
  ASSERT_FALSE(junk.ok());
  EXPECT_NE(junk.error().where.find("noise.wav"), std::string::npos);
  EXPECT_NE(junk.error().message.find("MP3"), std::string::npos);  // the formats it reads
  EXPECT_FALSE(LoadAudio(dir.path / "missing.flac").ok());
}

TEST(AudioTest, Mp3WrittenThroughLameReadsBackInTime) {
  const Folder dir;
  const auto r = Clicks(120, 120, 6.0);
  ASSERT_TRUE(SaveMp3(dir.path / "clicks.mp3", r.audio).ok());
  // Really MPEG audio, not WAV under another name: a frame sync or an ID3 tag first.
  std::ifstream file(dir.path / "clicks.mp3", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), {});
  ASSERT_GE(bytes.size(), 4u);
  EXPECT_TRUE(bytes.rfind("ID3", 0) == 0 ||
              (static_cast<unsigned char>(bytes[0]) == 0xff &&
               (static_cast<unsigned char>(bytes[1]) & 0xe0) == 0xe0));
  EXPECT_LT(bytes.size(), r.audio.samples.size());  // compressed: under a byte a sample

  auto back = LoadAudio(dir.path / "clicks.mp3");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  EXPECT_EQ(back->rate, r.audio.rate);
  // LAME's header frame lets the decoder take its delay and padding off: the same length, the
  // first click where it was written (within a millisecond).
  EXPECT_EQ(back->samples.size(), r.audio.samples.size());
  EXPECT_NEAR(FirstLoud(*back), FirstLoud(r.audio), 0.001 * r.audio.rate);
  auto beats = TrackBeats(*back);
  ASSERT_TRUE(beats.ok()) << beats.error().ToString();
  EXPECT_NEAR(beats->bpm, 120.0, 1.0);
  EXPECT_GE(BeatFMeasure(beats->times, r.beats, 0.07), 0.95);
}

TEST(AudioTest, AnMp3WithoutItsHeaderFrameIsReadToItsEnd) {
  const Folder dir;
  const auto r = Clicks(120, 120, 6.0);
  ASSERT_TRUE(SaveMp3(dir.path / "clicks.mp3", r.audio).ok());
  // Without LAME's first frame (a Xing/Info frame of MPEG-2 Layer III, 72000 * kbit/s / rate
  // bytes) the length libsndfile announces is only an estimate from the bit rate.
  std::ifstream file(dir.path / "clicks.mp3", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(file)), {});
  ASSERT_NE(bytes.find("Xing"), std::string::npos);
  static const int kKbps[16] = {0, 8, 16, 24, 32, 40, 48, 56, 64, 80, 96, 112, 128, 144, 160, 0};
  const auto header = static_cast<unsigned char>(bytes[2]);
  const std::size_t first = 72000 * kKbps[header >> 4] / r.audio.rate + ((header >> 1) & 1);
  ASSERT_LT(first, bytes.size());
  ASSERT_EQ(static_cast<unsigned char>(bytes[first]), 0xff);  // the next frame's sync
  std::ofstream(dir.path / "bare.mp3", std::ios::binary) << bytes.substr(first);
  auto back = LoadAudio(dir.path / "bare.mp3");
  ASSERT_TRUE(back.ok()) << back.error().ToString();
  // All of it, give or take the frames of encoder delay and padding nothing takes off now.
  EXPECT_NEAR(static_cast<double>(back->samples.size()),
              static_cast<double>(r.audio.samples.size()), 3 * 1152);
  auto beats = TrackBeats(*back);
  ASSERT_TRUE(beats.ok()) << beats.error().ToString();
  EXPECT_NEAR(beats->bpm, 120.0, 1.0);
}

}  // namespace
}  // namespace odori::observe
