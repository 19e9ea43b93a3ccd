#include "sim/motion/trajectory_planner.h"

#include <gtest/gtest.h>

#include <random>

#include "sim/motion/cubic_interpolation.h"
#include "sim/motion/retime.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::motion {
namespace {

using robot::testing::Nao;

Eigen::VectorXd RandomPosture(std::mt19937_64& rng) {
  const robot::RobotModel& nao = Nao();
  Eigen::VectorXd q(nao.num_positions());
  for (int i = 0; i < nao.num_positions(); ++i) {
    const robot::Joint& j = nao.joints()[nao.position_joints()[i]];
    q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
  }
  nao.ApplyMimic(&q);
  return q;
}

std::vector<Keypose> RandomRoutine(std::uint64_t seed, int count, double interval) {
  std::mt19937_64 rng(seed);
  std::vector<Keypose> out;
  for (int k = 0; k < count; ++k) out.push_back({0.5 + k * interval, RandomPosture(rng)});
  return out;
}

// Independent of CheckLimits: every sample's angle, and speeds and accelerations from the
// differences, starting and ending at rest.
void ExpectWithinLimits(const JointTrajectory& t, const JointLimits& l) {
  const Eigen::Index n = t.samples();
  for (Eigen::Index i = 0; i < t.q.rows(); ++i) {
    double v_before = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      ASSERT_GE(t.q(i, k), l.lower[i] - 1e-9) << "joint " << i << " sample " << k;
      ASSERT_LE(t.q(i, k), l.upper[i] + 1e-9) << "joint " << i << " sample " << k;
      const double v = k + 1 < n ? (t.q(i, k + 1) - t.q(i, k)) / t.dt : 0.0;
      ASSERT_LE(std::abs(v), l.velocity[i] * (1 + 1e-6)) << "joint " << i << " sample " << k;
      ASSERT_LE(std::abs(v - v_before) / t.dt, l.acceleration[i] * (1 + 1e-6) + 1e-6)
          << "joint " << i << " sample " << k;
      v_before = v;
    }
  }
}

TEST(CubicInterpolationTest, PassesItsPointsWithTheirVelocities) {
  auto f = CubicInterpolation::Through({{0.0, Eigen::Vector2d(0, 1), Eigen::Vector2d(0, 2)},
                                        {1.0, Eigen::Vector2d(1, -1), {}},
                                        {3.0, Eigen::Vector2d(2, 0), Eigen::Vector2d(-1, 0)}});
  ASSERT_TRUE(f.ok());
  EXPECT_TRUE(f->Value(1.0).isApprox(Eigen::Vector2d(1, -1)));
  EXPECT_TRUE(f->Value(3.0).isApprox(Eigen::Vector2d(2, 0)));
  EXPECT_NEAR((f->Velocity(1e-9) - Eigen::Vector2d(0, 2)).norm(), 0, 1e-6);
  EXPECT_NEAR(f->Velocity(1.0).norm(), 0, 1e-9);
  EXPECT_NEAR((f->Velocity(3.0 - 1e-9) - Eigen::Vector2d(-1, 0)).norm(), 0, 1e-6);
  // From (1 at rest) to (2, leaving at -1/s) over 2 s, halfway: the Hermite mean of the values
  // plus h/8 times the difference of the end velocities.
  EXPECT_NEAR(f->Value(2.0)[0], 1.5 + 2.0 / 8 * (0 - -1), 1e-12);
  EXPECT_FALSE(CubicInterpolation::Through({{0.0, Eigen::Vector2d(0, 0), {}}}).ok());
  EXPECT_FALSE(CubicInterpolation::Through(
                   {{1.0, Eigen::Vector2d(0, 0), {}}, {1.0, Eigen::Vector2d(1, 0), {}}})
                   .ok());
}

TEST(CubicInterpolationTest, BlendWeightIsC2FromOneToZero) {
  EXPECT_DOUBLE_EQ(BlendWeight(0), 1);
  EXPECT_DOUBLE_EQ(BlendWeight(1), 0);
  EXPECT_DOUBLE_EQ(BlendWeight(0.5), 0.5);
  const double h = 1e-4;
  for (double t : {0.0, 1.0}) {
    const double d1 = (BlendWeight(t + h) - BlendWeight(t - h)) / (2 * h);
    const double d2 = (BlendWeight(t + h) - 2 * BlendWeight(t) + BlendWeight(t - h)) / (h * h);
    EXPECT_NEAR(d1, 0, 1e-6);
    EXPECT_NEAR(d2, 0, 1e-3);
  }
}

TEST(TrajectoryPlannerTest, SlowRoutineReachesEveryKeyposeAtRest) {
  const robot::RobotModel& nao = Nao();
  const auto keyposes = RandomRoutine(7, 5, 2.0);
  auto plan = PlanTrajectory(nao, keyposes);
  ASSERT_TRUE(plan.ok()) << plan.error().ToString();
  const JointTrajectory& t = plan->trajectory;
  ExpectWithinLimits(t, LimitsOf(nao));
  EXPECT_LT(plan->report.max_keypose_error, 1e-3);
  EXPECT_TRUE(plan->report.filtered.empty());
  for (const Keypose& kp : keyposes) {
    Eigen::VectorXd q, qd;
    t.Sample(kp.time, &q, &qd);
    Eigen::VectorXd expected = kp.q;
    nao.ApplyMimic(&expected);
    EXPECT_LT((q - expected).cwiseAbs().maxCoeff(), 1e-3);
    // Zero velocity at the keypose: the samples either side are nearly equal.
    Eigen::VectorXd before, after;
    t.Sample(kp.time - t.dt, &before, &qd);
    t.Sample(kp.time + t.dt, &after, &qd);
    EXPECT_LT((after - before).cwiseAbs().maxCoeff() / (2 * t.dt), 0.05);
  }
}

TEST(TrajectoryPlannerTest, FastRoutinesDropLayersButNeverExceedALimit) {
  const robot::RobotModel& nao = Nao();
  const JointLimits limits = LimitsOf(nao);
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    for (double interval : {0.15, 0.3, 0.6}) {
      auto plan = PlanTrajectory(nao, RandomRoutine(seed, 8, interval));
      ASSERT_TRUE(plan.ok()) << plan.error().ToString();
      ExpectWithinLimits(plan->trajectory, limits);
      EXPECT_FALSE(CheckLimits(plan->trajectory, limits).has_value());
      EXPECT_LT(plan->report.overrun, 1.0);  // the limit tracker comes to rest soon after
      if (interval < 0.2) {
        EXPECT_FALSE(plan->report.reductions.empty() && plan->report.filtered.empty());
      }
    }
  }
}

TEST(TrajectoryPlannerTest, LimitTrackerFollowsAnImpossibleStepWithinLimits) {
  const robot::RobotModel& nao = Nao();
  const JointLimits limits = LimitsOf(nao);
  // Jumps between random postures every 0.15 s: no joint can follow a step.
  std::mt19937_64 rng(4);
  JointTrajectory t;
  t.q.resize(nao.num_positions(), 61);
  Eigen::VectorXd q = RandomPosture(rng);
  for (Eigen::Index k = 0; k < t.samples(); ++k) {
    if (k % 15 == 0 && k > 0) q = RandomPosture(rng);
    t.q.col(k) = q;
  }
  const Eigen::VectorXd last = t.q.col(t.samples() - 1);
  const std::vector<int> changed = EnforceLimits(limits, &t);
  EXPECT_EQ(static_cast<int>(changed.size()), nao.num_positions());
  ExpectWithinLimits(t, limits);
  // It comes to rest on the last target.
  EXPECT_LT((t.q.col(t.samples() - 1) - last).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(t.samples(), 61 + 200);
  // A trajectory already within limits is left exactly as it is.
  JointTrajectory still;
  still.q = last.replicate(1, 20);
  EXPECT_TRUE(EnforceLimits(limits, &still).empty());
  EXPECT_EQ(still.q, last.replicate(1, 20));
}

TEST(TrajectoryPlannerTest, FasterMusicKeepsFewerLayers) {
  const robot::RobotModel& nao = Nao();
  auto total_layers = [&](double interval) {
    auto plan = PlanTrajectory(nao, RandomRoutine(3, 8, interval));
    EXPECT_TRUE(plan.ok());
    double dropped = 0;
    for (const LayerReduction& r : plan->report.reductions)
      dropped += plan->report.layers - r.layers + (1 - r.weight);
    return dropped;
  };
  EXPECT_GT(total_layers(0.25), total_layers(0.5));
  EXPECT_GT(total_layers(0.5), total_layers(1.0));
}

TEST(TrajectoryPlannerTest, HipYawPitchDrivesBoth) {
  const robot::RobotModel& nao = Nao();
  auto keyposes = RandomRoutine(11, 4, 0.8);
  const int l = *nao.FindPosition("LHipYawPitch"), r = *nao.FindPosition("RHipYawPitch");
  keyposes[1].q[r] = -keyposes[1].q[l];  // contradicts the master: ignored
  auto plan = PlanTrajectory(nao, keyposes);
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(plan->trajectory.q.row(l), plan->trajectory.q.row(r));
}

TEST(TrajectoryPlannerTest, BadKeyposesAreNamed) {
  const robot::RobotModel& nao = Nao();
  auto keyposes = RandomRoutine(5, 3, 1.0);
  auto bad = keyposes;
  bad[2].time = bad[1].time;
  auto r = PlanTrajectory(nao, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "keypose 2");
  bad = keyposes;
  bad[1].q[*nao.FindPosition("LKneePitch")] = 3.0;
  r = PlanTrajectory(nao, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "keypose 1, joint LKneePitch");
  EXPECT_NE(r.error().message.find("outside its range"), std::string::npos);
  bad = keyposes;
  bad[0].q.resize(3);
  EXPECT_FALSE(PlanTrajectory(nao, bad).ok());
  EXPECT_FALSE(PlanTrajectory(nao, {keyposes[0]}).ok());
}

TEST(RetimeTest, TempoAndBeats) {
  auto t = RetimeToTempo({1.0, 1.7, 3.0}, 120);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(*t, (std::vector<double>{1.0, 1.5, 2.0}));
  t = RetimeToTempo({0.0, 1.0}, 60, 2);
  EXPECT_EQ(*t, (std::vector<double>{0.0, 2.0}));
  EXPECT_FALSE(RetimeToTempo({0.0}, 0).ok());
  t = RetimeToBeats({0, 1, 2}, {0.4, 0.9, 1.4, 1.9, 2.4}, 2);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(*t, (std::vector<double>{0.4, 1.4, 2.4}));
  auto few = RetimeToBeats({0, 1, 2}, {0.4, 0.9}, 1);
  ASSERT_FALSE(few.ok());
  EXPECT_NE(few.error().message.find("need 3 beats"), std::string::npos);
  EXPECT_FALSE(RetimeToBeats({0, 1}, {0.4, 0.3}, 1).ok());
}

}  // namespace
}  // namespace odori::motion
