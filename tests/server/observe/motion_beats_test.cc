#include "server/observe/motion_beats.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/observe/keyposes.h"
#include "tests/server/observe/synthetic_dancer.h"

namespace odori::observe {
namespace {

using ::testing::HasSubstr;

// The speeds the keypose detector measures on a scripted dancer (hands, feet, centre of mass).
KeyposeDetection Watch(const std::string& bvh) {
  auto motion = ParseBvh(bvh, "dancer.bvh");
  EXPECT_TRUE(motion.ok()) << motion.error().ToString();
  auto d = DetectKeyposes(*motion, {});
  EXPECT_TRUE(d.ok()) << d.error().ToString();
  return *d;
}

TEST(PauseCurveTest, EachMinimumIsAPulseAsHighAsItsDip) {
  // A steady speed of 2 with dips to 0.5 at 1 s and to 1.5 at 2 s, 100 samples a second; a run
  // of equal speeds counts at its middle.
  const double dt = 0.01;
  std::vector<double> speed(301, 2.0);
  for (int k = -10; k <= 10; ++k) {
    speed[static_cast<std::size_t>(100 + k)] = 0.5 + 1.5 * std::abs(k) / 10.0;
    speed[static_cast<std::size_t>(200 + k)] = 1.5 + 0.5 * std::abs(k) / 10.0;
  }
  for (int k = 99; k <= 101; ++k) speed[static_cast<std::size_t>(k)] = 0.5;
  const std::vector<double> curve = PauseCurve(speed, dt, 1.0, 0.04);
  ASSERT_EQ(curve.size(), speed.size());
  const auto peak = std::max_element(curve.begin(), curve.begin() + 150) - curve.begin();
  EXPECT_EQ(peak, 100);
  // The level is the mean over 1 s, never under the median speed (2): 1 - 0.5 / 2, and less.
  EXPECT_NEAR(curve[100], 0.75, 0.02);
  EXPECT_NEAR(curve[200], 0.25, 0.02);
  EXPECT_LT(curve[200], curve[100]);
  EXPECT_NEAR(curve[150], 0.0, 1e-9);  // nothing dips there
  // A Gaussian pulse: five frames off, exp(-(0.05 / 0.04)^2 / 2) of its height.
  EXPECT_NEAR(curve[105] / curve[100], std::exp(-0.5 * 0.05 * 0.05 / (0.04 * 0.04)), 0.05);
  EXPECT_TRUE(std::all_of(curve.begin(), curve.end(), [](double c) { return c >= 0 && c <= 1; }));
}

TEST(BodySpeedTest, EachSequenceCountsByItsTypicalSpeed) {
  // Two sequences, one ten times faster: each adds about 1 where it moves at its typical speed;
  // one that never moves adds nothing, and one that hardly moves counts against a tenth of the
  // fastest one rather than against its own jitter.
  std::vector<double> slow(100, 1.0), fast(100, 10.0), still(100, 0.0), jitter(100, 1e-6);
  const auto body = BodySpeed({slow, fast, still, jitter}, 0.01, 0.0);
  ASSERT_EQ(body.size(), 100u);
  EXPECT_NEAR(body[50], 2.0, 1e-5);
}

TEST(MotionBeatsTest, ADancerPausingOnATempoGivesItBack) {
  for (double bpm : {92.0, 110.0, 128.0}) {
    const testing::DancerScript script = testing::OnTempo(bpm, 16.0);
    const KeyposeDetection d = Watch(testing::DancerBvh(script));
    auto beats = TrackMotionBeats(d.speeds, 1.0 / script.fps);
    ASSERT_TRUE(beats.ok()) << beats.error().ToString();
    // Within 1.5 BPM; a beat on every pause, and every beat from the first pause to the last on
    // one (+/- 40 ms, a quarter of a pause's hold). The train goes on before and after them.
    EXPECT_NEAR(beats->bpm, bpm, 1.5) << bpm;
    EXPECT_NEAR(beats->interval, 60.0 / bpm, 60.0 / bpm * 0.015) << bpm;
    std::vector<double> among;
    for (double t : beats->times)
      if (t > script.pauses.front() - 0.1 && t < script.pauses.back() + 0.1) among.push_back(t);
    EXPECT_EQ(BeatFMeasure(among, script.pauses, 0.04), 1.0) << bpm;
    EXPECT_EQ(beats->hop, 1.0 / script.fps);
    EXPECT_EQ(beats->onset.size(), d.speeds.front().size());
  }
}

TEST(MotionBeatsTest, PausesOnSomeBeatsOfATempoStillGiveThatTempo) {
  // The observation material's dancer: pauses three or four beats of 120 BPM apart, a squat
  // and a step between. The beats that fit every pause are the half seconds.
  const testing::DancerScript script{{1.75, 3.75, 5.25, 7.25, 8.75, 10.75}, 12.0, 120.0, 3, 1};
  const KeyposeDetection d = Watch(testing::DancerBvh(script));
  auto beats = TrackMotionBeats(d.speeds, 1.0 / script.fps);
  ASSERT_TRUE(beats.ok()) << beats.error().ToString();
  EXPECT_NEAR(beats->bpm, 120.0, 1.5);
  for (double pause : script.pauses) {
    const double nearest = *std::min_element(
        beats->times.begin(), beats->times.end(),
        [&](double a, double b) { return std::abs(a - pause) < std::abs(b - pause); });
    EXPECT_NEAR(nearest, pause, 0.04) << pause;
  }
}

TEST(MotionBeatsTest, ThePreferredTempoDecidesBetweenOctaves) {
  // Pauses every 0.8 s: 75 BPM, or 150 with a beat between every two pauses; both fit them.
  const testing::DancerScript script = testing::OnTempo(75, 16.0);
  const KeyposeDetection d = Watch(testing::DancerBvh(script));
  for (double preferred : {75.0, 150.0}) {
    MotionBeatOptions options;
    options.preferred_bpm = preferred;
    auto beats = TrackMotionBeats(d.speeds, 1.0 / script.fps, options);
    ASSERT_TRUE(beats.ok()) << beats.error().ToString();
    EXPECT_NEAR(beats->bpm, preferred, 1.5);
  }
}

TEST(MotionBeatsTest, ADriftingTempoIsFollowed) {
  // Pauses from 100 BPM speeding up to 115 over 24 s.
  testing::DancerScript script;
  script.seconds = 24.0;
  for (double t = 1.0; t < 23.5; t += 60.0 / (100.0 + 15.0 * t / 24.0)) script.pauses.push_back(t);
  const KeyposeDetection d = Watch(testing::DancerBvh(script));
  auto beats = TrackMotionBeats(d.speeds, 1.0 / script.fps);
  ASSERT_TRUE(beats.ok()) << beats.error().ToString();
  EXPECT_GE(BeatFMeasure(beats->times, script.pauses, 0.05), 0.9);
}

TEST(MotionBeatsTest, NoRhythmInAShortOrRestlessMotion) {
  const KeyposeDetection brief = Watch(testing::DancerBvh(testing::OnTempo(110, 3.0, 0.5)));
  auto short_one = TrackMotionBeats(brief.speeds, 1.0 / 120);
  ASSERT_FALSE(short_one.ok());
  EXPECT_THAT(short_one.error().message, HasSubstr("four of the slowest"));
  const KeyposeDetection restless = Watch(testing::RestlessDancerBvh(12.0, 120.0));
  auto none = TrackMotionBeats(restless.speeds, 1.0 / 120);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.error().message, HasSubstr("never slows down"));
  MotionBeatOptions backwards;
  backwards.min_bpm = 150;
  backwards.max_bpm = 90;
  EXPECT_FALSE(TrackMotionBeats(brief.speeds, 1.0 / 120, backwards).ok());
}

}  // namespace
}  // namespace odori::observe
