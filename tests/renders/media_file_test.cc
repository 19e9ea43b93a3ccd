#include "renders/media_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "renders/video_writer.h"

namespace odori::renders {
namespace {

using ::testing::HasSubstr;

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("odori-media-" + std::to_string(::getpid()) + "-" + name);
}

Image Frame(int index) {
  Image image;
  image.width = 64;
  image.height = 48;
  image.rgb.assign(64 * 48 * 3, static_cast<std::uint8_t>(40 + 4 * (index % 50)));
  return image;
}

// Silence with a short 1 kHz click at each of `clicks` (s).
Soundtrack Clicks(int rate, double seconds, const std::vector<double>& clicks) {
  Soundtrack s;
  s.rate = rate;
  s.samples.assign(static_cast<std::size_t>(seconds * rate), 0.0f);
  for (double t : clicks)
    for (int i = 0; i < rate / 50; ++i)  // 20 ms
      s.samples[static_cast<std::size_t>(t * rate) + i] =
          0.8f * static_cast<float>(std::sin(2 * M_PI * 1000.0 * i / rate));
  return s;
}

// Times (s) where the sound first rises above half of its peak after a quiet stretch.
std::vector<double> ClickTimes(const Soundtrack& s) {
  std::vector<double> found;
  float peak = 0;
  for (float x : s.samples) peak = std::max(peak, std::abs(x));
  std::size_t quiet_until = 0;
  for (std::size_t i = 0; i < s.samples.size(); ++i) {
    if (std::abs(s.samples[i]) > 0.5f * peak) {
      if (i >= quiet_until) found.push_back(static_cast<double>(i) / s.rate);
      quiet_until = i + static_cast<std::size_t>(s.rate / 10);
    }
  }
  return found;
}

std::vector<MediaStream> Write(const std::filesystem::path& path, VideoFormat format, int frames,
                               const Soundtrack* sound) {
  auto writer = VideoWriter::Open(path, format, 64, 48, 25.0, sound);
  EXPECT_TRUE(writer.ok()) << writer.error().ToString();
  if (!writer.ok()) return {};
  for (int f = 0; f < frames; ++f) EXPECT_TRUE((*writer)->Add(Frame(f)).ok());
  auto finished = (*writer)->Finish();
  EXPECT_TRUE(finished.ok()) << finished.error().ToString();
  auto streams = ProbeMedia(path);
  EXPECT_TRUE(streams.ok()) << streams.error().ToString();
  return streams.ok() ? *streams : std::vector<MediaStream>{};
}

class MediaWithMusicTest : public ::testing::TestWithParam<VideoFormat> {};

TEST_P(MediaWithMusicTest, SoundIsTheMusicFromItsStartAndLastsAsLongAsThePictures) {
  const bool mp4 = GetParam() == VideoFormat::kMp4;
  const auto path = Temp(mp4 ? "music.mp4" : "music.webm");
  // Clicks at 1.0 and 1.5 s of the music; the video starts 0.5 s into it: 0.5 and 1.0 s.
  Soundtrack music = Clicks(44100, 4.0, {1.0, 1.5});
  music.start = 0.5;
  const auto streams = Write(path, GetParam(), 50, &music);  // 2 s at 25 fps
  ASSERT_EQ(streams.size(), 2u);
  const MediaStream& video = streams[0];
  const MediaStream& audio = streams[1];
  EXPECT_EQ(video.kind, MediaStream::Kind::kVideo);
  EXPECT_EQ(video.codec, mp4 ? "h264" : "vp9");
  EXPECT_EQ(video.frames, 50);
  EXPECT_NEAR(video.duration, 2.0, 1e-6);
  EXPECT_EQ(video.width, 64);
  EXPECT_EQ(audio.kind, MediaStream::Kind::kAudio);
  EXPECT_EQ(audio.codec, mp4 ? "aac" : "opus");
  EXPECT_EQ(audio.channels, 1);
  EXPECT_NEAR(audio.duration, 2.0, 0.03);

  auto decoded = DecodeSoundtrack(path);
  ASSERT_TRUE(decoded.ok()) << decoded.error().ToString();
  const std::vector<double> clicks = ClickTimes(*decoded);
  ASSERT_EQ(clicks.size(), 2u);
  EXPECT_NEAR(clicks[0], 0.5, 0.01);
  EXPECT_NEAR(clicks[1], 1.0, 0.01);
  std::filesystem::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Containers, MediaWithMusicTest,
                         ::testing::Values(VideoFormat::kMp4, VideoFormat::kWebm));

TEST(MediaFileTest, ShortMusicIsFollowedBySilenceAndLateMusicPrecededByIt) {
  const auto path = Temp("short.mp4");
  Soundtrack music = Clicks(22050, 1.0, {0.2});
  music.start = -0.5;  // half a second of silence, then the music
  const auto streams = Write(path, VideoFormat::kMp4, 75, &music);  // 3 s
  ASSERT_EQ(streams.size(), 2u);
  EXPECT_NEAR(streams[1].duration, 3.0, 0.05);
  EXPECT_EQ(streams[1].sample_rate, 22050);  // AAC has the music's own rate
  auto decoded = DecodeSoundtrack(path);
  ASSERT_TRUE(decoded.ok());
  const std::vector<double> clicks = ClickTimes(*decoded);
  ASSERT_EQ(clicks.size(), 1u);
  EXPECT_NEAR(clicks[0], 0.7, 0.01);
  std::filesystem::remove(path);
}

TEST(MediaFileTest, OpusResamplesToItsOwnRate) {
  const auto path = Temp("resampled.webm");
  Soundtrack music = Clicks(44100, 2.0, {0.6});
  const auto streams = Write(path, VideoFormat::kWebm, 25, &music);
  ASSERT_EQ(streams.size(), 2u);
  auto decoded = DecodeSoundtrack(path);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded->rate, 48000);
  const std::vector<double> clicks = ClickTimes(*decoded);
  ASSERT_EQ(clicks.size(), 1u);
  EXPECT_NEAR(clicks[0], 0.6, 0.01);
  std::filesystem::remove(path);
}

TEST(MediaFileTest, WithoutMusicThereIsOnlyAPictureStream) {
  const auto path = Temp("silent.mp4");
  const auto streams = Write(path, VideoFormat::kMp4, 10, nullptr);
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_EQ(streams[0].kind, MediaStream::Kind::kVideo);
  EXPECT_FALSE(DecodeSoundtrack(path).ok());
  std::filesystem::remove(path);
}

TEST(MediaFileTest, SameFramesAndMusicGiveTheSameBytes) {
  Soundtrack music = Clicks(44100, 2.0, {0.3});
  std::string bytes[2];
  for (int run = 0; run < 2; ++run) {
    const auto path = Temp("same" + std::to_string(run) + ".mp4");
    Write(path, VideoFormat::kMp4, 20, &music);
    std::ifstream in(path, std::ios::binary);
    bytes[run].assign(std::istreambuf_iterator<char>(in), {});
    std::filesystem::remove(path);
  }
  EXPECT_GT(bytes[0].size(), 1000u);
  EXPECT_TRUE(bytes[0] == bytes[1]);
}

TEST(MediaFileTest, RefusesWhatCannotBeWritten) {
  Soundtrack music = Clicks(44100, 1.0, {0.3});
  auto webp = VideoWriter::Open(Temp("x.webp"), VideoFormat::kAnimatedWebp, 64, 48, 25, &music);
  ASSERT_FALSE(webp.ok());
  EXPECT_THAT(webp.error().ToString(), HasSubstr("no sound"));
  Soundtrack empty;
  empty.rate = 44100;
  auto silent = VideoWriter::Open(Temp("x.mp4"), VideoFormat::kMp4, 64, 48, 25, &empty);
  ASSERT_FALSE(silent.ok());
  EXPECT_THAT(silent.error().ToString(), HasSubstr("no samples"));
  EXPECT_FALSE(std::filesystem::exists(Temp("x.mp4")));
  auto probe = ProbeMedia(Temp("missing.mp4"));
  ASSERT_FALSE(probe.ok());
  EXPECT_THAT(probe.error().ToString(), HasSubstr("missing.mp4"));
}

}  // namespace
}  // namespace odori::renders
