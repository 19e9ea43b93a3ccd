#include "server/observe/beat_tracker.h"

#include <gtest/gtest.h>

#include "tests/server/observe/synthetic_audio.h"

namespace odori::observe {
namespace {

using testing::Band;
using testing::Clicks;

double MeanOffset(const std::vector<double>& detected, const std::vector<double>& reference) {
  double sum = 0;
  int n = 0;
  for (double d : detected) {
    double best = 1e9;
    for (double r : reference)
      if (std::abs(d - r) < std::abs(best)) best = d - r;
    if (std::abs(best) < 0.1) sum += best, ++n;
  }
  return n ? sum / n : 1e9;
}

TEST(BeatTrackerTest, SteadyClicks) {
  for (double bpm : {72.0, 100.0, 128.0, 150.0}) {
    const auto r = Clicks(bpm, bpm, 20.0);
    auto beats = TrackBeats(r.audio);
    ASSERT_TRUE(beats.ok()) << beats.error().ToString();
    EXPECT_NEAR(beats->bpm, bpm, 1.0) << bpm;
    EXPECT_GE(BeatFMeasure(beats->times, r.beats, 0.07), 0.95) << bpm;
    EXPECT_LT(std::abs(MeanOffset(beats->times, r.beats)), 0.02) << bpm;
  }
}

TEST(BeatTrackerTest, ClicksThatSpeedUp) {
  const auto r = Clicks(96, 110, 30.0);
  auto beats = TrackBeats(r.audio);
  ASSERT_TRUE(beats.ok());
  EXPECT_GE(BeatFMeasure(beats->times, r.beats, 0.07), 0.95);
}

TEST(BeatTrackerTest, ABandThatDriftsBothWays) {
  // Tracked out from the middle, each beat found where the last predicts it: the ends, 10%
  // away from the average tempo, are followed too.
  for (const auto& [from, to] : {std::pair{100.0, 124.0}, {128.0, 108.0}}) {
    const auto r = testing::DriftingBand(from, to, 30.0);
    auto beats = TrackBeats(r.audio);
    ASSERT_TRUE(beats.ok());
    EXPECT_GE(BeatFMeasure(beats->times, r.beats, 0.07), 0.95) << from << "->" << to;
  }
}

TEST(BeatTrackerTest, ABandKeepsItsTempo) {
  for (double bpm : {90.0, 120.0}) {
    const auto r = Band(bpm, 20.0);
    auto beats = TrackBeats(r.audio);
    ASSERT_TRUE(beats.ok());
    EXPECT_NEAR(beats->bpm, bpm, 1.5) << bpm;
    EXPECT_GE(BeatFMeasure(beats->times, r.beats, 0.07), 0.9) << bpm;
  }
}

TEST(BeatTrackerTest, FMeasure) {
  EXPECT_DOUBLE_EQ(BeatFMeasure({1.0, 2.0}, {1.0, 2.0}), 1.0);
  EXPECT_DOUBLE_EQ(BeatFMeasure({1.0, 2.05}, {1.0, 2.0, 3.0, 4.0}), 2 * 1.0 * 0.5 / 1.5);
  EXPECT_DOUBLE_EQ(BeatFMeasure({1.2}, {1.0}), 0.0);
  // One detection matches one reference only.
  EXPECT_DOUBLE_EQ(BeatFMeasure({1.0, 1.01}, {1.0}), 2 * 0.5 * 1.0 / 1.5);
}

TEST(BeatTrackerTest, TooShortForFourSlowBeats) {
  EXPECT_FALSE(TrackBeats(Clicks(120, 120, 2.0).audio).ok());
}

}  // namespace
}  // namespace odori::observe
