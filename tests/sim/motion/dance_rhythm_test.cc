#include "sim/motion/dance_rhythm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace odori::motion {
namespace {

// A one-joint trajectory sampled every 10 ms from t0 over `seconds`.
JointTrajectory OneJoint(const std::function<double(double)>& q, double seconds, double t0 = 0) {
  JointTrajectory t;
  t.t0 = t0;
  t.dt = 0.01;
  const auto n = static_cast<Eigen::Index>(std::llround(seconds / t.dt)) + 1;
  t.q.resize(1, n);
  for (Eigen::Index s = 0; s < n; ++s) t.q(0, s) = q(t.dt * static_cast<double>(s));
  return t;
}

// Speed 1 - cos(2 pi t / T): the joint stops every T seconds, nowhere else.
JointTrajectory StopsEvery(double period, int stops, double t0 = 0) {
  const double w = 2 * M_PI / period;
  return OneJoint([w](double t) { return t - std::sin(w * t) / w; }, period * stops, t0);
}

TEST(DanceRhythmTest, KinematicBeatsAreWhereTheJointStops) {
  const std::vector<double> beats = KinematicBeats(StopsEvery(0.5, 4, 2.0));
  ASSERT_EQ(beats.size(), 5u);  // the stops at the two ends are pauses too
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(beats[k], 2.0 + 0.5 * k, 0.011) << k;
}

TEST(DanceRhythmTest, AHeldPoseIsOneBeatAtItsMiddle) {
  // Up over 0.5 s, held 0.5 s, down over 0.5 s.
  const auto q = [](double t) { return t < 0.5 ? t : (t < 1.0 ? 0.5 : 0.5 - (t - 1.0)); };
  const std::vector<double> beats = KinematicBeats(OneJoint(q, 1.5));
  ASSERT_EQ(beats.size(), 1u);
  EXPECT_NEAR(beats[0], 0.75, 0.011);
}

TEST(DanceRhythmTest, RipplesWithinAMoveAreNotBeats) {
  // Speed 1 + 0.02 sin: local minima, each far below the prominence asked for.
  const auto q = [](double t) { return t - 0.02 * std::cos(40 * t) / 40; };
  EXPECT_TRUE(KinematicBeats(OneJoint(q, 2.0)).empty());
  KinematicBeatOptions loose;
  loose.min_prominence = 0.0;
  loose.smoothing = 0.0;
  EXPECT_FALSE(KinematicBeats(OneJoint(q, 2.0), loose).empty());
}

TEST(DanceRhythmTest, SpeedCountsOnlyTheRowsAsked) {
  JointTrajectory t;
  t.dt = 0.1;
  t.q.resize(2, 3);
  t.q << 0, 1, 2,  //
      0, 0, 0;
  EXPECT_NEAR(JointSpeeds(t)[1], 10.0, 1e-12);
  EXPECT_NEAR(JointSpeeds(t, {1})[1], 0.0, 1e-12);
  EXPECT_NEAR(JointSpeeds(t)[0], 10.0, 1e-12);  // one-sided at the ends
}

TEST(DanceRhythmTest, BeatAlignmentScoreIsTheMeanGaussianOfTheNearestDistance) {
  const std::vector<double> kinematic = KinematicBeats(StopsEvery(0.5, 4));
  // On the beats: about 1 (the found beats are within a sample of the stops).
  EXPECT_GT(BeatAlignmentScore({0.5, 1.0, 1.5}, kinematic), 0.99);
  // 0.1 s off every beat, sigma 0.1 s: exp(-1/2).
  EXPECT_NEAR(BeatAlignmentScore({0.6, 1.1, 1.6}, {0.5, 1.0, 1.5}), std::exp(-0.5), 1e-12);
  // Halfway between stops: exp(-0.25^2 / 0.02).
  EXPECT_NEAR(BeatAlignmentScore({0.75}, {0.5, 1.0}), std::exp(-3.125), 1e-12);
  // A wider sigma forgives more.
  EXPECT_GT(BeatAlignmentScore({0.75}, {0.5, 1.0}, 0.3), 0.7);
  // Mixed: the mean over music beats, each to its nearest kinematic beat.
  EXPECT_NEAR(BeatAlignmentScore({0.5, 0.8}, {1.0, 0.5}), 0.5 * (1.0 + std::exp(-0.04 / 0.02)),
              1e-12);
  EXPECT_EQ(BeatAlignmentScore({0.5}, {}), 0.0);
  EXPECT_TRUE(std::isnan(BeatAlignmentScore({}, {0.5})));
}

FootTrack Track(const std::function<Eigen::Vector3d(double)>& p,
                const std::function<bool(double)>& contact, int samples) {
  FootTrack f;
  for (int k = 0; k < samples; ++k) {
    const double t = 0.01 * k;
    f.time.push_back(t);
    f.p_W.push_back(p(t));
    f.contact.push_back(contact(t));
  }
  return f;
}

TEST(DanceRhythmTest, FootSkatingCountsSlidesInContactOnly) {
  const auto always = [](double) { return true; };
  // A planted foot never slides, nor does one that lifts (z) in place.
  const FootTrack planted = Track([](double) { return Eigen::Vector3d(0, 0.05, 0); }, always, 101);
  const FootTrack lifting =
      Track([](double t) { return Eigen::Vector3d(0, -0.05, 0.1 * t); }, always, 101);
  FootSkating s = MeasureFootSkating({planted, lifting});
  EXPECT_EQ(s.contact_samples, 200);
  EXPECT_EQ(s.sliding_samples, 0);
  EXPECT_EQ(s.fraction, 0.0);

  // Sliding at 5 cm/s during the first half of one second, then still.
  const FootTrack sliding =
      Track([](double t) { return Eigen::Vector3d(0.05 * std::min(t, 0.5), 0, 0); }, always, 101);
  s = MeasureFootSkating({sliding});
  EXPECT_EQ(s.contact_samples, 100);
  EXPECT_EQ(s.sliding_samples, 50);
  EXPECT_NEAR(s.fraction, 0.5, 1e-12);
  EXPECT_NEAR(s.max_slide_speed, 0.05, 1e-9);
  // Below a higher threshold it does not count.
  EXPECT_EQ(MeasureFootSkating({sliding}, 0.06).sliding_samples, 0);

  // A foot moving through the air (no contact) is a step, not a slide.
  const FootTrack stepping = Track([](double t) { return Eigen::Vector3d(0.3 * t, 0, 0.02); },
                                   [](double t) { return t < 0.2 || t > 0.8; }, 101);
  s = MeasureFootSkating({stepping});
  EXPECT_GT(s.contact_samples, 0);
  EXPECT_EQ(s.sliding_samples, s.contact_samples);  // 0.3 m/s while touching: all slides
  EXPECT_LT(s.contact_samples, 100);
  EXPECT_EQ(MeasureFootSkating({}).fraction, 0.0);
}

}  // namespace
}  // namespace odori::motion
