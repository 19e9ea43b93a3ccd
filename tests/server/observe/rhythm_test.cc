#include "server/observe/rhythm.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/observe/observation.h"
#include "tests/server/observe/synthetic_audio.h"
#include "tests/server/observe/synthetic_dancer.h"
#include "tests/server/space/test_space.h"

namespace odori::observe {
namespace {

const space::testing::Bundled& Nao() { return space::testing::BundledCase(); }

BvhMotion Parse(const std::string& bvh) {
  auto motion = ParseBvh(bvh, "dancer.bvh");
  EXPECT_TRUE(motion.ok()) << motion.error().ToString();
  return std::move(*motion);
}

// Keypose times, each near its pause.
void ExpectOnPauses(const std::vector<ObservedKeypose>& keyposes, const std::vector<double>& pauses,
                    double tolerance) {
  ASSERT_EQ(keyposes.size(), pauses.size());
  for (std::size_t k = 0; k < pauses.size(); ++k)
    EXPECT_NEAR(keyposes[k].time, pauses[k], tolerance) << k;
}

// A dancer pausing on every beat of 100 BPM, with a step and a squat on the way.
testing::DancerScript OnHundred() {
  testing::DancerScript script = testing::OnTempo(100, 14.0, 1.2);
  script.squat_after = 2;
  script.step_after = 6;
  return script;
}

TEST(RhythmTest, WithoutMusicTheKeyposesAreOnTheMotionsOwnBeats) {
  const testing::DancerScript script = OnHundred();
  auto o = Observe(Parse(testing::DancerBvh(script)), Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(o.ok()) << o.error().ToString();
  EXPECT_EQ(o->rhythm.source, RhythmSource::kMotion);
  EXPECT_FALSE(o->rhythm.music);
  ASSERT_TRUE(o->rhythm.motion);
  EXPECT_NEAR(o->beats.bpm, 100.0, 1.5);
  EXPECT_EQ(o->beats.times, o->rhythm.motion->times);
  // Every pause is a keypose, on its beat (the hold's middle, +/- 40 ms).
  ExpectOnPauses(o->keyposes, script.pauses, 0.04);
  for (const ObservedKeypose& k : o->keyposes)
    EXPECT_EQ(k.time, o->beats.times[static_cast<std::size_t>(k.beat)]);
  EXPECT_TRUE(o->rhythm.filled.empty());
}

TEST(RhythmTest, MusicTheDancerDidNotDanceToIsNotFollowed) {
  const testing::DancerScript script = OnHundred();
  const BvhMotion motion = Parse(testing::DancerBvh(script));
  // Clicks at the dancer's tempo, half a beat off every pause; then clicks at a tempo of their
  // own. Neither has the dancer's pauses on its beats: the motion's rhythm is used, and says so.
  const testing::Rhythm off = testing::Clicks(100, 100, 14.0, 22050, 0.9);  // 0.3 s off
  for (const testing::Rhythm& music : {off, testing::Clicks(137, 137, 14.0)}) {
    auto o = Observe(motion, music.audio, Nao().robot.model, Nao().robot.couplings);
    ASSERT_TRUE(o.ok()) << o.error().ToString();
    ASSERT_TRUE(o->rhythm.music);
    EXPECT_EQ(o->rhythm.source, RhythmSource::kMotion);
    EXPECT_EQ(o->rhythm.pauses, script.pauses.size());
    EXPECT_LT(static_cast<double>(o->rhythm.pauses_on_music),
              o->rhythm.needed * static_cast<double>(o->rhythm.pauses));
    EXPECT_FALSE(o->rhythm.fits);
    EXPECT_NEAR(o->rhythm.chance, 2 * 0.1 / o->rhythm.music->interval, 1e-9);
    EXPECT_NEAR(o->rhythm.needed, o->rhythm.chance + 0.5 * (1 - o->rhythm.chance), 1e-9);
    EXPECT_NEAR(o->beats.bpm, 100.0, 1.5);
    ExpectOnPauses(o->keyposes, script.pauses, 0.04);
  }
  // Half a beat off: none of the pauses was within 0.1 s of a click.
  auto o = Observe(motion, off.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o->rhythm.pauses_on_music, 0u);
}

TEST(RhythmTest, MusicTheDancerDancedToIsFollowed) {
  // The paper's case: the pauses on the music's beats (120 BPM clicks from 0.25 s).
  const testing::Rhythm music = testing::Clicks(120, 120, 12.0);
  const testing::DancerScript script{{1.75, 3.75, 5.25, 7.25, 8.75, 10.75}, 12.0, 120.0, 3, 1};
  auto o = Observe(Parse(testing::DancerBvh(script)), music.audio, Nao().robot.model,
                   Nao().robot.couplings);
  ASSERT_TRUE(o.ok()) << o.error().ToString();
  EXPECT_EQ(o->rhythm.source, RhythmSource::kMusic);
  ASSERT_TRUE(o->rhythm.music);
  ASSERT_TRUE(o->rhythm.motion);
  EXPECT_EQ(o->beats.times, o->rhythm.music->times);
  EXPECT_EQ(o->rhythm.pauses, script.pauses.size());
  EXPECT_EQ(o->rhythm.pauses_on_music, script.pauses.size());
  EXPECT_TRUE(o->rhythm.fits);
  // The keyposes are the music's beats, as V-A-3 has them.
  ExpectOnPauses(o->keyposes, script.pauses, 0.03);
  for (const ObservedKeypose& k : o->keyposes)
    EXPECT_EQ(k.time, o->rhythm.music->times[static_cast<std::size_t>(k.beat)]);
}

// A detection made by hand: five sequences whose speeds dip every half second, the centre of
// mass and both hands pausing together only at the given times.
KeyposeDetection Hand(const std::vector<double>& together, double seconds, double dt) {
  KeyposeDetection d;
  d.sequences = {"LeftHand", "RightHand", "LeftFoot", "RightFoot", "centre of mass"};
  const auto frames = static_cast<std::size_t>(std::lround(seconds / dt)) + 1;
  for (std::size_t s = 0; s < 5; ++s) {
    std::vector<double> speed(frames);
    for (std::size_t f = 0; f < frames; ++f)
      speed[f] = 1.0 - std::cos(2 * std::numbers::pi * static_cast<double>(f) * dt / 0.5);
    d.speeds.push_back(std::move(speed));
  }
  d.candidates = {together, together, {}, {}, together};
  return d;
}

TEST(RhythmTest, LongStretchesWithoutAPauseGetTheBeatNearestToOne) {
  // Whole-body pauses at 1 s and 11 s only: on the motion's beats (120 BPM, the half seconds)
  // the 10 s between them gets a keypose 2 to 4 s after the first (no one beat could split it
  // into parts of 4 s), then one that leaves no part longer than 4 s.
  const double dt = 0.01;
  const KeyposeDetection d = Hand({1.0, 11.0}, 14.0, dt);
  auto r = ChooseRhythm(d, dt, nullptr);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  ASSERT_TRUE(r->motion);
  EXPECT_NEAR(r->motion->bpm, 120.0, 1.5);
  EXPECT_EQ(r->pauses, 2u);
  ASSERT_EQ(r->filled.size(), 2u);
  EXPECT_GE(r->filled[0], 3.0 - 1e-9);
  EXPECT_LE(r->filled[0], 5.0 + 1e-9);
  std::vector<double> edges = {0.0};
  edges.insert(edges.end(), r->keyposes.begin(), r->keyposes.end());
  edges.push_back(14.0);
  for (std::size_t g = 0; g + 1 < edges.size(); ++g)
    EXPECT_LE(edges[g + 1] - edges[g], 4.0) << edges[g];
  for (double t : r->filled)
    EXPECT_NE(std::find(r->motion->times.begin(), r->motion->times.end(), t),
              r->motion->times.end());
  // Without filling, only the two.
  RhythmOptions strict;
  strict.max_gap = 100.0;
  auto bare = ChooseRhythm(d, dt, nullptr, strict);
  ASSERT_TRUE(bare.ok());
  EXPECT_EQ(bare->keyposes.size(), 2u);
  EXPECT_TRUE(bare->filled.empty());
  // A speed that never dips deep enough fills nothing.
  RhythmOptions shallow;
  shallow.fill_depth = 1.01;
  auto none = ChooseRhythm(d, dt, nullptr, shallow);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->filled.empty());
}

TEST(RhythmTest, WithoutMusicOrARhythmOfItsOwnThereIsNothingToFollow) {
  auto o = Observe(Parse(testing::RestlessDancerBvh(12.0, 120.0)), Nao().robot.model,
                   Nao().robot.couplings);
  ASSERT_FALSE(o.ok());
  EXPECT_THAT(o.error().ToString(), ::testing::HasSubstr("never slows down"));
  EXPECT_STREQ(RhythmSourceName(RhythmSource::kMusic), "music");
  EXPECT_STREQ(RhythmSourceName(RhythmSource::kMotion), "motion");
}

}  // namespace
}  // namespace odori::observe
