#include "server/observe/observation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <sstream>
#include <string>

#include "server/observe/observed_demonstration.h"
#include "server/space/learning.h"
#include "tests/server/observe/nao_feet.h"
#include "tests/server/observe/synthetic_audio.h"
#include "tests/server/observe/synthetic_dancer.h"
#include "tests/server/space/test_space.h"

namespace odori::observe {
namespace {

using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;

// Clicks at 120 BPM from 0.25 s: the dancer pauses on six of them, squats between the first
// and second pause and steps forward with the left foot between the third and fourth.
struct Scene {
  testing::Rhythm music = testing::Clicks(120, 120, 12.0);
  testing::DancerScript script{{1.75, 3.75, 5.25, 7.25, 8.75, 10.75}, 12.0, 120.0, 3, 1};
  BvhMotion motion;
  Scene() {
    auto m = ParseBvh(testing::DancerBvh(script), "dancer.bvh");
    EXPECT_TRUE(m.ok()) << m.error().ToString();
    motion = std::move(*m);
  }
};

const space::testing::Bundled& Nao() { return space::testing::BundledCase(); }

double At(const Eigen::VectorXd& q, const char* joint) {
  return q[*Nao().robot.model.FindPosition(joint)];
}

TEST(ObservationTest, ASyntheticDancerGivesItsPausesAsKeyposesWithTheirLegTasks) {
  const Scene scene;
  auto o = Observe(scene.motion, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(o.ok()) << o.error().ToString();
  EXPECT_NEAR(o->beats.bpm, 120.0, 1.0);
  ASSERT_EQ(o->keyposes.size(), scene.script.pauses.size());
  for (std::size_t k = 0; k < o->keyposes.size(); ++k) {
    const ObservedKeypose& key = o->keyposes[k];
    EXPECT_NEAR(key.time, scene.script.pauses[k], 0.03) << k;
    EXPECT_EQ(key.time, o->beats.times[static_cast<std::size_t>(key.beat)]);
    // The head turns 30 sin(pi k / 2) degrees at pause k (from 1) and nods 10 + 10 cos(pi k).
    const double pause = static_cast<double>(k + 1);
    EXPECT_NEAR(At(key.q, "HeadYaw"), 30 * std::sin(std::numbers::pi * pause / 2) * kDeg,
                1.5 * kDeg)
        << k;
    EXPECT_NEAR(At(key.q, "HeadPitch"), (10 + 10 * std::cos(std::numbers::pi * pause)) * kDeg,
                1.5 * kDeg)
        << k;
    EXPECT_LT(key.leg_error, 0.005) << k;
    EXPECT_TRUE(Nao().robot.couplings.Check(Nao().robot.model, key.q).empty()) << k;
  }
  // The squat and the step are found where the script puts them.
  auto find = [&](LegTaskKind kind) {
    return std::find_if(o->leg_tasks.begin(), o->leg_tasks.end(),
                        [&](const LegTask& t) { return t.kind == kind; });
  };
  const auto squat = find(LegTaskKind::kSquat), step = find(LegTaskKind::kLeftStep);
  ASSERT_NE(squat, o->leg_tasks.end());
  ASSERT_NE(step, o->leg_tasks.end());
  EXPECT_GT(squat->t0, 1.75);
  EXPECT_LT(squat->tf, 3.75);
  EXPECT_NEAR(squat->stride.z(), -0.15 * 0.85 / 0.80, 0.01);
  EXPECT_GT(step->t0, 5.25);
  EXPECT_LT(step->tf, 7.25);
  // 40 cm of an 80 cm leg, as 0.85 m; Eq. 1 leaves out the slow start and end of the swing.
  EXPECT_NEAR(step->stride.x(), 0.40 * 0.85 / 0.80, 0.05);
  EXPECT_EQ(find(LegTaskKind::kRightStep), o->leg_tasks.end());
  // Before the step NAO stands over both feet, its legs alike and a little bent as it stands to
  // dance; after it the left foot is ahead and the right behind, as far as NAO slides them.
  const Eigen::VectorXd& before = o->keyposes[2].q;
  const Eigen::VectorXd& after = o->keyposes[3].q;
  EXPECT_NEAR(At(before, "LHipPitch"), At(before, "RHipPitch"), 0.02);
  EXPECT_NEAR(At(before, "LKneePitch"), At(before, "RKneePitch"), 0.02);
  EXPECT_GT(At(before, "LKneePitch"), 0.2);
  EXPECT_LT(At(before, "LKneePitch"), 0.8);
  EXPECT_LT(At(after, "LHipPitch"), At(after, "RHipPitch") - 0.15);
  EXPECT_EQ(o->leg_tasks[o->keyposes[3].leg_task].kind, LegTaskKind::kStand);
  // Every keypose stands on both feet with its centre of mass over them.
  for (std::size_t k = 0; k < o->keyposes.size(); ++k) {
    const balance::Stance stance = testing::StandOnGround(Nao().robot.model, o->keyposes[k].q);
    EXPECT_EQ(stance.support.size(), 2u) << k;
    EXPECT_GT(stance.com_margin(), 0.0) << k;
  }
}

// The same capture recorded with z up: the hips' position turned a quarter about x and the root
// turned with it, the skeleton's offsets (its rest pose) still standing along y.
std::string ZUp(const std::string& bvh) {
  std::istringstream in(bvh);
  std::ostringstream out;
  bool motion = false;
  for (std::string line; std::getline(in, line);) {
    if (motion && !line.empty() && line.rfind("Frame", 0) != 0) {
      std::istringstream values(line);
      double x, y, z, rz, rx, ry;
      values >> x >> y >> z >> rz >> rx >> ry;
      std::string rest;
      std::getline(values, rest);
      out << x << ' ' << -z << ' ' << y << " 0 90 0" << rest << '\n';
      continue;
    }
    motion = motion || line == "MOTION";
    out << line << '\n';
  }
  return out.str();
}

TEST(ObservationTest, TheGroundIsWhereTheDancerStandsWhateverTheRestPose) {
  const Scene scene;
  auto upright = Observe(scene.motion, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(upright.ok()) << upright.error().ToString();
  auto z_up = ParseBvh(ZUp(testing::DancerBvh(scene.script)), "z-up.bvh");
  ASSERT_TRUE(z_up.ok()) << z_up.error().ToString();
  auto lying = Observe(*z_up, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(lying.ok()) << lying.error().ToString();
  // The same squat and step at the same times, NAO's legs and head the same in every keypose
  // (an arm's elbow yaw is free where the elbow is straight, and may flip).
  ASSERT_EQ(lying->leg_tasks.size(), upright->leg_tasks.size());
  for (std::size_t i = 0; i < upright->leg_tasks.size(); ++i) {
    EXPECT_EQ(lying->leg_tasks[i].kind, upright->leg_tasks[i].kind) << i;
    EXPECT_NEAR(lying->leg_tasks[i].t0, upright->leg_tasks[i].t0, 0.02) << i;
  }
  ASSERT_EQ(lying->keyposes.size(), upright->keyposes.size());
  for (std::size_t k = 0; k < upright->keyposes.size(); ++k)
    for (const char* joint :
         {"HeadYaw", "HeadPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
          "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"})
      EXPECT_NEAR(At(lying->keyposes[k].q, joint), At(upright->keyposes[k].q, joint), 1e-3)
          << k << " " << joint;
}

TEST(ObservationTest, KeyposesBecomeElementsWithProvenanceAndARoutineOnTheBeats) {
  const Scene scene;
  auto o = Observe(scene.motion, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(o.ok()) << o.error().ToString();
  space::DanceSpace s(Nao().definition);
  std::vector<std::string> clamped;
  const space::Demonstration demo = ObservedDemonstration(
      *o, Nao().robot.model, s.definition(), "dancer", "dancer.bvh", "0123456789abcdef", &clamped);
  ASSERT_EQ(demo.poses.size(), o->keyposes.size());
  EXPECT_THAT(demo.poses[4].name, HasSubstr("keypose 5 (beat"));
  EXPECT_THAT(demo.poses[4].name, HasSubstr("STAND"));
  auto learned = space::Learn(&s, Nao().robot.model, demo);
  ASSERT_TRUE(learned.ok()) << learned.error().ToString();
  EXPECT_GT(learned->new_elements[0], 1);  // the head turns between keyposes
  EXPECT_GT(learned->new_elements[1], 1);
  EXPECT_GT(learned->new_elements[2], 1);  // standing, squatting ... stepped
  EXPECT_EQ(learned->postures, static_cast<std::int64_t>(o->keyposes.size()));
  ASSERT_TRUE(learned->routine);
  ASSERT_EQ(s.routines().size(), 1u);
  const space::Routine& routine = s.routines()[0];
  ASSERT_EQ(routine.steps.size(), o->keyposes.size());
  for (std::size_t k = 0; k < routine.steps.size(); ++k)
    EXPECT_DOUBLE_EQ(routine.steps[k].time, o->keyposes[k].time);
  // Provenance: each learned element names the demonstration and the keypose it came from.
  ASSERT_EQ(s.demonstrations().size(), 1u);
  EXPECT_EQ(s.demonstrations()[0].format, "bvh-observation");
  EXPECT_EQ(s.demonstrations()[0].source, "dancer.bvh");
  const space::ElementTable& legs = s.elements(2);
  for (std::size_t r = 0; r < legs.size(); ++r) {
    EXPECT_EQ(legs.source(r), s.demonstrations()[0].id);
    EXPECT_LT(static_cast<std::size_t>(legs.pose(r)), demo.poses.size());
  }
  // The same files again: nothing added.
  auto again = space::Learn(&s, Nao().robot.model, demo);
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->already_learned);
}

TEST(ObservationTest, NoPauseOnABeatIsAnErrorThatNamesWhatWasMissing) {
  // A dancer who never slows down, with music: nothing pauses on its beats, and the motion has
  // no rhythm of its own to fall back on.
  Scene scene;
  auto restless = ParseBvh(testing::RestlessDancerBvh(12.0, 120.0), "restless.bvh");
  ASSERT_TRUE(restless.ok());
  auto o = Observe(*restless, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_FALSE(o.ok());
  EXPECT_THAT(o.error().ToString(), HasSubstr("keyposes"));
  EXPECT_THAT(o.error().ToString(), HasSubstr("music beats"));
  // A skeleton map naming a joint the capture lacks is refused, naming the role.
  ObserveOptions options;
  options.skeleton_table = {{"head", "Skull"}};
  auto h = Observe(scene.motion, scene.music.audio, Nao().robot.model, Nao().robot.couplings,
                   options);
  ASSERT_FALSE(h.ok());
  EXPECT_THAT(h.error().ToString(), HasSubstr("skeleton map, head: the capture has no joint"));
}

TEST(ObservationTest, TheDancerRenamedBeyondRecognitionIsObservedAlike) {
  // Every joint renamed: the roles come from the skeleton's shape, and the keyposes are the same.
  const Scene scene;
  std::string text = testing::DancerBvh(scene.script);
  int n = 0;
  for (std::size_t at = 0; (at = text.find("JOINT ", at)) != std::string::npos; at += 6) {
    const std::size_t end = text.find('\n', at);
    text.replace(at + 6, end - at - 6, "j" + std::to_string(++n));
  }
  auto renamed = ParseBvh(text, "renamed.bvh");
  ASSERT_TRUE(renamed.ok()) << renamed.error().ToString();
  ASSERT_EQ(renamed->Find("LeftForeArm"), -1);
  auto named = Observe(scene.motion, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  auto shaped = Observe(*renamed, scene.music.audio, Nao().robot.model, Nao().robot.couplings);
  ASSERT_TRUE(named.ok()) << named.error().ToString();
  ASSERT_TRUE(shaped.ok()) << shaped.error().ToString();
  EXPECT_EQ(shaped->skeleton.found[static_cast<std::size_t>(Role::kLeftForearm)].Describe(),
            "topology");
  // Joints in file order: Hips, Spine, Neck, Head, LeftArm, LeftForeArm, ...
  EXPECT_EQ(shaped->skeleton.left_forearm, "j5");
  ASSERT_EQ(shaped->keyposes.size(), named->keyposes.size());
  for (std::size_t k = 0; k < named->keyposes.size(); ++k) {
    EXPECT_EQ(shaped->keyposes[k].frame, named->keyposes[k].frame) << k;
    EXPECT_TRUE(shaped->keyposes[k].q.isApprox(named->keyposes[k].q, 1e-9)) << k;
  }
}

}  // namespace
}  // namespace odori::observe
