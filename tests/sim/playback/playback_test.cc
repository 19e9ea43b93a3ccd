#include "sim/playback/playback.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/balance/compensation.h"
#include "sim/motion/dance_rhythm.h"
#include "sim/motion/trajectory_planner.h"
#include "sim/playback/dance_fit.h"
#include "sim/playback/routine_plan.h"
#include "tests/sim/test_poses.h"

namespace odori::playback {
namespace {

using sim::testing::Feet;
using sim::testing::Nao;
using sim::testing::Set;
using sim::testing::Standing;

motion::JointTrajectory Hold(const Eigen::VectorXd& q, double seconds) {
  motion::JointTrajectory t;
  t.dt = 0.01;
  t.q = q.replicate(1, static_cast<Eigen::Index>(seconds / t.dt) + 1);
  return t;
}

// Both shins leaning back 0.55 rad over flat feet: the COM is well behind the heels.
Eigen::VectorXd Leaning() {
  Eigen::VectorXd q = Standing();
  Set(&q, "LAnklePitch", 0.55);
  Set(&q, "RAnklePitch", 0.55);
  return q;
}

// Arms out and one knee bent over 0.8 s, and back: a routine that stays up, with compensation.
Result<RoutinePlan> ArmSwingAndKneeBend() {
  Eigen::VectorXd arms = Standing();
  Set(&arms, "LShoulderPitch", -0.8);
  Set(&arms, "RShoulderRoll", -0.9);
  Set(&arms, "LKneePitch", 0.5);
  Set(&arms, "LHipPitch", -0.25);
  Set(&arms, "LAnklePitch", -0.25);
  balance::LegIk ik(Nao(), Feet());
  return PlanRoutine(ik, {{0.0, Standing()}, {0.8, arms}, {1.6, Standing()}});
}

TEST(PlaybackTest, StandingPoseStaysUpForTenSeconds) {
  PlaybackOptions options;
  options.tail = 0;
  auto r = Play(Nao(), Feet(), Hold(Standing(), 10.0), options);
  ASSERT_TRUE(r.ok()) << r.error().ToString();
  EXPECT_FALSE(r->fell) << r->fall_reason << " at " << r->fall_time;
  EXPECT_FALSE(r->exploded);
  EXPECT_NEAR(r->simulated, 10.0, 1e-9);
  EXPECT_GT(r->min_com_margin, 0.02);
  EXPECT_GT(r->min_zmp_margin, 0.01);
  EXPECT_LT(r->max_tracking_error, 0.01);
  EXPECT_EQ(r->series.size(), 1000u);
}

TEST(PlaybackTest, FeetOfAStandingRobotDoNotSkate) {
  PlaybackOptions options;
  options.tail = 0;
  RoutinePlan plan;
  plan.trajectory = Hold(Standing(), 2.0);
  auto r = Play(Nao(), Feet(), plan.trajectory, options);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->series.front().p_WSole.size(), 2u);
  const DanceFit fit = MeasureDanceFit(plan, *r, {"l_sole", "r_sole"}, {}, "steps");
  EXPECT_GE(fit.skating.contact_samples, 2 * 190);
  EXPECT_EQ(fit.skating.sliding_samples, 0);
  EXPECT_LT(fit.skating.max_slide_speed, motion::kFootSlideSpeed);  // settling only
  EXPECT_TRUE(std::isnan(fit.beat_alignment));  // no beats given
  EXPECT_TRUE(fit.kinematic_beats.empty());     // it never moves
}

TEST(PlaybackTest, KeyposesAreTheKinematicBeatsOfAPlannedRoutine) {
  // Arms up and down on keyposes every 0.6 s: the planner holds each keypose at zero velocity,
  // so the joints' speed has its minima there.
  std::vector<motion::Keypose> keyposes;
  for (int k = 0; k < 6; ++k) {
    Eigen::VectorXd q = Standing();
    Set(&q, "LShoulderPitch", k % 2 ? -0.5 : 1.2);
    Set(&q, "RShoulderPitch", k % 2 ? 1.2 : -0.5);
    keyposes.push_back({0.6 * k, q});
  }
  auto planned = motion::PlanTrajectory(Nao(), keyposes);
  ASSERT_TRUE(planned.ok()) << planned.error().ToString();
  RoutinePlan plan;
  plan.trajectory = planned->trajectory;
  const std::vector<double> kinematic = motion::KinematicBeats(plan.trajectory);
  ASSERT_EQ(kinematic.size(), 6u);  // every keypose, the first and last (at rest) included
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(kinematic[k], 0.6 * k, 0.03) << k;
  const DanceFit on = MeasureDanceFit(plan, {}, {}, TempoBeats(0.0, 3.0, 100), "tempo");
  EXPECT_GT(on.beat_alignment, 0.9);
  EXPECT_EQ(on.music_beats.size(), 6u);
  // Beats halfway between the keyposes fit badly.
  const DanceFit off = MeasureDanceFit(plan, {}, {}, TempoBeats(0.9, 2.7, 100), "tempo");
  EXPECT_LT(off.beat_alignment, 0.1);
}

TEST(PlaybackTest, ZmpOfAStillRobotIsItsComProjection) {
  Eigen::VectorXd q = Standing();
  Set(&q, "LShoulderPitch", -1.2);  // arms up and to one side shift the COM off centre
  Set(&q, "LShoulderRoll", 0.8);
  auto r = Play(Nao(), Feet(), Hold(q, 2.0));
  ASSERT_TRUE(r.ok());
  ASSERT_FALSE(r->fell);
  for (const BalanceSample& s : r->series)
    if (s.time > 1.0) {
      EXPECT_LT((s.zmp - s.com).norm(), 0.003) << "at " << s.time;
    }
}

TEST(PlaybackTest, PostureFarOutsideTheFeetFallsWhenItGetsThere) {
  // Stand for 1 s, then lean back over 0.3 s and hold.
  const robot::RobotModel& nao = Nao();
  std::vector<motion::Keypose> keyposes = {
      {0.0, Standing()}, {1.0, Standing()}, {1.3, Leaning()}, {4.0, Leaning()}};
  auto planned = motion::PlanTrajectory(nao, keyposes);
  ASSERT_TRUE(planned.ok());
  auto r = Play(nao, Feet(), planned->trajectory);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->fell);
  EXPECT_GT(r->fall_time, 1.1);
  EXPECT_LT(r->fall_time, 2.5);
  EXPECT_EQ(r->fall_reason, "tilt");  // the torso tips past 40 degrees before anything lands
  EXPECT_LT(r->min_com_margin, 0.0);
  // It stops soon after the fall.
  EXPECT_LT(r->simulated, r->fall_time + 0.6);
}

TEST(PlaybackTest, StaticCompensationTurnsAFallIntoAStand) {
  const robot::RobotModel& nao = Nao();
  auto fallen = Play(nao, Feet(), Hold(Leaning(), 3.0));
  ASSERT_TRUE(fallen.ok());
  EXPECT_TRUE(fallen->fell);
  balance::LegIk ik(nao, Feet());
  const balance::StaticResult fixed = balance::CompensateStatic(ik, Leaning(), 0.01);
  ASSERT_TRUE(fixed.balanced);
  auto stood = Play(nao, Feet(), Hold(fixed.q, 3.0));
  ASSERT_TRUE(stood.ok());
  EXPECT_FALSE(stood->fell) << stood->fall_reason << " at " << stood->fall_time;
  EXPECT_GT(stood->min_com_margin, 0.005);
}

TEST(PlaybackTest, SameRoutineTwiceGivesIdenticalReports) {
  const robot::RobotModel& nao = Nao();
  auto plan = ArmSwingAndKneeBend();
  ASSERT_TRUE(plan.ok()) << plan.error().ToString();
  auto a = Play(nao, Feet(), plan->trajectory);
  auto b = Play(nao, Feet(), plan->trajectory);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a->fell) << a->fall_reason << " at " << a->fall_time;
  EXPECT_EQ(a->fell, b->fell);
  EXPECT_EQ(a->min_com_margin, b->min_com_margin);
  EXPECT_EQ(a->min_zmp_margin, b->min_zmp_margin);
  EXPECT_EQ(a->max_tracking_error, b->max_tracking_error);
  ASSERT_EQ(a->series.size(), b->series.size());
  for (std::size_t k = 0; k < a->series.size(); ++k) {
    EXPECT_EQ(a->series[k].zmp, b->series[k].zmp);
    EXPECT_EQ(a->series[k].com, b->series[k].com);
  }
  for (std::size_t j = 0; j < a->peak_torques.size(); ++j) {
    EXPECT_EQ(a->peak_torques[j].torque, b->peak_torques[j].torque);
    // Motors never push harder than the URDF allows.
    EXPECT_LE(a->peak_torques[j].torque, a->peak_torques[j].effort * (1 + 1e-9))
        << a->peak_torques[j].joint;
  }
}

TEST(PlaybackTest, RecordingStatesForAVideoLeavesTheBalanceSamplingAlone) {
  // A video at 10 fps keeps states every 0.1 s, while the
  // margins are still found on the 10 ms grid (a dip between two frames is not missed).
  const robot::RobotModel& nao = Nao();
  auto plan = ArmSwingAndKneeBend();
  ASSERT_TRUE(plan.ok()) << plan.error().ToString();
  PlaybackOptions plain;
  PlaybackOptions video = plain;
  video.record_states = true;
  video.state_period = 0.1;
  auto a = Play(nao, Feet(), plan->trajectory, plain);
  auto b = Play(nao, Feet(), plan->trajectory, video);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(a->states.empty());
  EXPECT_EQ(b->states.size(), static_cast<std::size_t>(std::floor(b->simulated / 0.1 + 1e-9)));
  EXPECT_EQ(a->series.size(), b->series.size());
  EXPECT_NEAR(b->series[1].time - b->series[0].time, 0.01, 1e-12);
  EXPECT_EQ(a->min_com_margin, b->min_com_margin);
  EXPECT_EQ(a->min_zmp_margin, b->min_zmp_margin);
  EXPECT_EQ(a->min_zmp_margin_time, b->min_zmp_margin_time);
}

TEST(PlaybackTest, InputsThatCannotBeSimulatedAreRefused) {
  motion::JointTrajectory bad = Hold(Standing(), 0.5);
  bad.q(3, 10) = std::nan("");
  auto r = Play(Nao(), Feet(), bad);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("not finite"), std::string::npos);
  bad = Hold(Standing(), 0.5);
  bad.q.conservativeResize(5, Eigen::NoChange);
  EXPECT_FALSE(Play(Nao(), Feet(), bad).ok());
  PlaybackOptions options;
  options.physics.time_step = 0;
  r = Play(Nao(), Feet(), Hold(Standing(), 0.5), options);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "physics.time_step");
}

}  // namespace
}  // namespace odori::playback
