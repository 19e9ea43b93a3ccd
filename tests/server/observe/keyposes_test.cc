#include "server/observe/keyposes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace odori::observe {
namespace {

TEST(PauseTest, MinimaBelowTheThresholdWithMotionBetween) {
  //                            0  1  2  3  4  5    6    7  8  9  10 11
  const std::vector<double> v = {5, 4, 1, 4, 6, 2, 1.5, 2, 3, 2, 1, 6};
  // Frame 2 is a pause; 6 is one (6 > max between them); 10 is a minimum below 2 but only 3
  // happened since 6, not above max_speed 5: the same pause, and 10 is slower, so it replaces 6.
  EXPECT_EQ(PauseCandidates(v, 2.0, 5.0), (std::vector<Eigen::Index>{2, 10}));
  EXPECT_EQ(PauseCandidates(v, 2.0, 2.5), (std::vector<Eigen::Index>{2, 6, 10}));
  EXPECT_TRUE(PauseCandidates(v, 0.5, 5.0).empty());
}

TEST(PauseTest, BeatsNeedTwoEffectorsAndTheCentreOfMass) {
  const std::vector<double> beats = {0.5, 1.0, 1.5, 2.0};
  // Beat 1.0: both hands and the COM. Beat 1.5: one hand and the COM. Beat 2.0: two effectors,
  // no COM. 0.62 is too far from 0.5.
  const auto keyposes =
      CombineWithBeats({{1.03, 1.52, 0.62}, {0.98, 2.01}, {2.04}}, {1.01, 1.49}, beats, 0.1);
  EXPECT_EQ(keyposes, (std::vector<double>{1.0}));
}

// A synthetic dancer: arms and legs sweep between poses and hold still for 2 hold s (0.15 s by
// default) on the "pause" beats; the other beats pass mid-motion.
std::string Dancer(const std::vector<double>& pauses, double seconds, double fps,
                   double hold = 0.075) {
  std::ostringstream bvh;
  bvh << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 90 0\n CHANNELS 6 Xposition Yposition Zposition "
         "Zrotation Xrotation Yrotation\n";
  auto limb = [&](const char* upper, const char* lower, double x, double y, double len) {
    bvh << " JOINT " << upper << "\n {\n  OFFSET " << x << ' ' << y << " 0\n  CHANNELS 3 "
        << "Zrotation Xrotation Yrotation\n  JOINT " << lower << "\n  {\n   OFFSET 0 " << -len
        << " 0\n   CHANNELS 3 Zrotation Xrotation Yrotation\n   End Site\n   {\n    OFFSET 0 -5 "
           "0\n   }\n  }\n }\n";
  };
  limb("LeftArm", "LeftHand", 20, 50, 30);
  limb("RightArm", "RightHand", -20, 50, 30);
  limb("LeftUpLeg", "LeftFoot", 10, -5, 45);
  limb("RightUpLeg", "RightFoot", -10, -5, 45);
  bvh << "}\nMOTION\n";
  const int frames = static_cast<int>(seconds * fps) + 1;
  bvh << "Frames: " << frames << "\nFrame Time: " << 1.0 / fps << "\n";
  auto phase = [&](double t) {
    // 0 while holding at a pause; between pauses a smoothstep from k to k + 1.
    std::vector<double> edges = {0.0};
    for (double p : pauses) {
      edges.push_back(p - hold);
      edges.push_back(p + hold);
    }
    edges.push_back(seconds);
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
      if (t > edges[e + 1]) continue;
      const double k = static_cast<double>(e / 2);
      if (e % 2 == 1) return k + 1.0;  // holding
      const double u = (t - edges[e]) / (edges[e + 1] - edges[e]);
      return k + u * u * (3 - 2 * u);
    }
    return static_cast<double>(pauses.size());
  };
  for (int f = 0; f < frames; ++f) {
    const double s = phase(f / fps);
    bvh << "0 0 0 0 0 0";
    for (int limb_index = 0; limb_index < 4; ++limb_index) {
      // Every limb swings all the way from one side to the other between two pauses.
      const double swing = (30 + 5 * limb_index) * std::cos(std::numbers::pi * s);
      bvh << ' ' << swing << " 0 0 " << 0.5 * swing << " 0 0";
    }
    bvh << "\n";
  }
  return bvh.str();
}

TEST(KeyposeTest, ASyntheticDancerPausesOnItsBeats) {
  const double fps = 120;
  std::vector<double> beats;
  for (double t = 0.5; t < 6.0; t += 0.5) beats.push_back(t);
  const std::vector<double> pauses = {1.0, 2.5, 3.0, 4.5};
  auto motion = ParseBvh(Dancer(pauses, 6.0, fps), "dancer.bvh");
  ASSERT_TRUE(motion.ok()) << motion.error().ToString();
  auto keyposes = DetectKeyposes(*motion, beats);
  ASSERT_TRUE(keyposes.ok()) << keyposes.error().ToString();
  EXPECT_EQ(keyposes->times, pauses);
  ASSERT_EQ(keyposes->sequences.size(), 5u);
  EXPECT_EQ(keyposes->sequences.back(), "centre of mass");
  for (const auto& speed : keyposes->speeds)
    EXPECT_EQ(speed.size(), static_cast<std::size_t>(motion->frames.rows()));
  KeyposeOptions other;
  other.hands = {"l_wrist", "RightHand"};
  auto missing = DetectKeyposes(*motion, beats, other);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("l_wrist"), std::string::npos);
}

TEST(KeyposeTest, AHoldOfTheWholeBodyIsAKeyposeOnEveryBeatInIt) {
  // Held for 1.2 s around 3 s: each part's slowest moment lands anywhere in the hold, but every
  // beat inside it is a keypose, as are the brief pauses at 1 and 5 s.
  const double fps = 120;
  auto motion = ParseBvh(Dancer({1.0, 3.0, 5.0}, 6.0, fps, 0.6), "holder.bvh");
  ASSERT_TRUE(motion.ok()) << motion.error().ToString();
  std::vector<double> beats;
  for (double t = 0.25; t < 6.0; t += 0.25) beats.push_back(t);
  auto d = DetectKeyposes(*motion, beats);
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  ASSERT_FALSE(d->holds.empty());
  const auto hold = std::find_if(d->holds.begin(), d->holds.end(),
                                 [](const Hold& h) { return h.from < 3.0 && h.to > 3.0; });
  ASSERT_NE(hold, d->holds.end());
  EXPECT_LE(hold->from, 2.41);
  EXPECT_GE(hold->to, 3.59);
  EXPECT_LT(hold->to - hold->from, 1.2 + 0.6);
  for (double t : {2.5, 2.75, 3.0, 3.25, 3.5})
    EXPECT_NE(std::find(d->times.begin(), d->times.end(), t), d->times.end()) << t;
  EXPECT_NE(std::find(d->times.begin(), d->times.end(), 1.0), d->times.end());
  EXPECT_EQ(std::find(d->times.begin(), d->times.end(), 2.0), d->times.end());  // mid-motion
  // Holds alone, on beats given by hand.
  KeyposeDetection by_hand;
  by_hand.holds = {{1.0, 2.1}};
  EXPECT_EQ(KeyposesOnBeats(by_hand, {0.5, 1.0, 1.5, 2.0, 2.5}),
            (std::vector<double>{1.0, 1.5, 2.0}));
}

TEST(KeyposeTest, TheCentreOfMassComesFromTheBodysSegments) {
  // The dancer's hips never move: a centre of mass of the hips alone stays put, while the mean
  // of every joint swings with the limbs.
  auto motion = ParseBvh(Dancer({1.0, 2.0}, 3.0, 120), "dancer.bvh");
  ASSERT_TRUE(motion.ok());
  KeyposeOptions hips_only;
  hips_only.body = {{"Hips", "Hips", 1.0}};
  auto still = DetectKeyposes(*motion, {}, hips_only);
  ASSERT_TRUE(still.ok());
  auto mean = DetectKeyposes(*motion, {});
  ASSERT_TRUE(mean.ok());
  EXPECT_LT(TypicalSpeed(still->speeds.back()), 1e-9);
  EXPECT_GT(TypicalSpeed(mean->speeds.back()), 1.0);
  // Halfway between two joints, weighted: the hips and a hand at a quarter of the mass moves a
  // quarter as fast as the hand, which the body frame does not hold still here.
  KeyposeOptions hand_share;
  hand_share.body = {{"Hips", "Hips", 0.75}, {"LeftHand", "LeftHand", 0.25}};
  auto quarter = DetectKeyposes(*motion, {}, hand_share);
  ASSERT_TRUE(quarter.ok());
  KeyposeOptions hand_only;
  hand_only.body = {{"LeftHand", "LeftHand", 1.0}};
  auto whole = DetectKeyposes(*motion, {}, hand_only);
  ASSERT_TRUE(whole.ok());
  EXPECT_NEAR(TypicalSpeed(quarter->speeds.back()), 0.25 * TypicalSpeed(whole->speeds.back()),
              1e-6);
  KeyposeOptions missing;
  missing.body = {{"Hips", "Pelvis", 1.0}};
  auto bad = DetectKeyposes(*motion, {}, missing);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("Pelvis"), std::string::npos);
}

}  // namespace
}  // namespace odori::observe
