#include "server/observe/leg_tasks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace odori::observe {
namespace {

constexpr double kDt = 0.01;

using Path = std::vector<Eigen::Vector3d>;

// 4 s of a dancer: a left step from 0.5 to 1.1 s (20 cm forward, lifted 5 cm at its middle), a
// squat from 2.0 to 3.0 s (waist 8 cm down and back), the right foot slipping 1 cm at 3.5 s.
struct Dance {
  Path left, right, waist;
};

double Smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

Dance Make(double lift) {
  Dance d;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * kDt;
    const double s = (t - 0.5) / 0.6;
    const double arc = (s > 0 && s < 1) ? lift * std::sin(std::numbers::pi * s) : 0.0;
    d.left.emplace_back(0.2 * Smooth(s), 0.05, arc);
    const double slip = 0.01 * Smooth((t - 3.5) / 0.2);
    d.right.emplace_back(slip, -0.05, 0.0);
    const double squat =
        (t > 2.0 && t < 3.0) ? 0.04 * (1 - std::cos(2 * std::numbers::pi * (t - 2.0))) : 0.0;
    d.waist.emplace_back(0.1 * Smooth(s), 0.0, 0.3 - squat);
  }
  return d;
}

TEST(LegTaskTest, StepSquatAndStandAreRecognised) {
  const Dance d = Make(0.05);
  const auto tasks = RecognizeLegTasks(d.left, d.right, d.waist, kDt);
  ASSERT_EQ(tasks.size(), 5u);  // STAND STEP STAND SQUAT STAND
  EXPECT_EQ(tasks[0].kind, LegTaskKind::kStand);
  const LegTask& step = tasks[1];
  EXPECT_EQ(step.kind, LegTaskKind::kLeftStep);
  EXPECT_NEAR(step.t0, 0.5, 0.08);
  EXPECT_NEAR(step.tf, 1.1, 0.08);
  EXPECT_NEAR(step.stride.x(), 0.2, 0.02);
  // The 5 cm lift strays from the plain cubic: a mid-point near the top of the arc.
  ASSERT_TRUE(step.mid_point.has_value());
  EXPECT_NEAR(step.t1, 0.8, 0.06);
  EXPECT_NEAR(step.mid_point->z(), 0.05, 0.005);
  EXPECT_EQ(tasks[2].kind, LegTaskKind::kStand);
  const LegTask& squat = tasks[3];
  EXPECT_EQ(squat.kind, LegTaskKind::kSquat);
  EXPECT_NEAR(squat.t0, 2.0, 0.03);
  EXPECT_NEAR(squat.t1, 2.5, 0.03);
  EXPECT_NEAR(squat.tf, 3.0, 0.03);
  EXPECT_NEAR(squat.stride.z(), -0.08, 0.002);
  // The right foot's 1 cm slip is not a step.
  EXPECT_EQ(tasks[4].kind, LegTaskKind::kStand);
  EXPECT_NEAR(tasks[4].tf, 4.0, 1e-9);
}

TEST(LegTaskTest, AFlatStepHasNoMidPointAndItsTrajectoryEndsAtRest) {
  const Dance d = Make(0.0);
  const auto tasks = RecognizeLegTasks(d.left, d.right, d.waist, kDt);
  const auto step = std::find_if(tasks.begin(), tasks.end(),
                                 [](const LegTask& t) { return t.kind == LegTaskKind::kLeftStep; });
  ASSERT_NE(step, tasks.end());
  EXPECT_FALSE(step->mid_point.has_value());
  const auto start = d.left[static_cast<std::size_t>(std::lround(step->t0 / kDt))];
  const auto path = StepTrajectory(*step, start, Eigen::Vector3d::Zero(), kDt);
  ASSERT_GE(path.size(), 3u);
  EXPECT_LT((path.front() - start).norm(), 1e-9);
  EXPECT_LT((path.back() - (start + step->stride)).norm(), 1e-9);
  EXPECT_LT((path[path.size() - 1] - path[path.size() - 2]).norm(), 1e-3);  // slows to rest
  // A lifted step's trajectory goes through its mid-point.
  const Dance lifted = Make(0.05);
  const auto lifted_tasks = RecognizeLegTasks(lifted.left, lifted.right, lifted.waist, kDt);
  const LegTask& s = lifted_tasks[1];
  const auto arc = StepTrajectory(s, lifted.left[static_cast<std::size_t>(std::lround(s.t0 / kDt))],
                                  Eigen::Vector3d(0.3, 0, 0), kDt);
  const auto at = static_cast<std::size_t>(std::lround((s.t1 - s.t0) / kDt));
  ASSERT_LT(at, arc.size());
  EXPECT_LT((arc[at] - *s.mid_point).norm(), 1e-6);
}

TEST(LegTaskTest, ModelledFeetAreThePlantedFeetAndTheStepsCubic) {
  const Dance d = Make(0.05);
  const auto tasks = RecognizeLegTasks(d.left, d.right, d.waist, kDt);
  const FootPaths model = ModelFootPaths(tasks, d.left, d.right, kDt);
  ASSERT_EQ(model.left.size(), d.left.size());
  ASSERT_EQ(model.right.size(), d.right.size());
  const LegTask& step = tasks[1];
  const auto f0 = static_cast<std::size_t>(std::lround(step.t0 / kDt));
  const auto ff = static_cast<std::size_t>(std::lround(step.tf / kDt));
  const auto path = StepTrajectory(step, d.left[f0], Eigen::Vector3d::Zero(), kDt);
  // The swing foot follows the cubic: it starts where the foot was, ends a stride on, and is
  // near the dancer's foot throughout (the cubic through the mid-point is not the sine arc).
  EXPECT_LT((model.left[f0] - d.left[f0]).norm(), 1e-9);
  EXPECT_LT((model.left[ff] - (d.left[f0] + step.stride)).norm(), 1e-6);
  for (std::size_t f = f0; f <= ff; ++f) EXPECT_LT((model.left[f] - d.left[f]).norm(), 0.02) << f;
  // The support foot is planted during the step; the right foot's slip at 3.5 s is held away.
  for (std::size_t f = f0; f <= ff; ++f) EXPECT_EQ(model.right[f], d.right[f0]);
  EXPECT_LT(model.right.back().x(), 1e-9);
  EXPECT_GT(d.right.back().x(), 0.009);
  EXPECT_GE(path.size(), ff - f0);
}

TEST(LegTaskTest, ThresholdsDecide) {
  const Dance d = Make(0.05);
  LegTaskOptions strict;
  strict.l_step = 0.5;   // longer than the step
  strict.l_squat = 0.2;  // deeper than the squat
  const auto tasks = RecognizeLegTasks(d.left, d.right, d.waist, kDt, strict);
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].kind, LegTaskKind::kStand);
  EXPECT_TRUE(RecognizeLegTasks({}, {}, {}, kDt).empty());
}

}  // namespace
}  // namespace odori::observe
