#include "server/app/played_routine.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "server/space/choregraphe_export.h"
#include "server/space/demonstration.h"
#include "server/space/routine_export.h"
#include "sim/balance/support.h"
#include "sim/playback/playback.h"
#include "tests/server/space/test_space.h"

namespace odori::app {
namespace {

using ::testing::HasSubstr;
namespace st = space::testing;

constexpr double kDeg = 180.0 / M_PI;

// tap-phrase-a of the bundled space as odori play dances it.
struct PlayedCase {
  space::Routine routine;
  space::DanceSpace ds = st::LearnedBundledSpace();
  playback::PlayedRoutine played;
};

PlayedCase PlayTapPhrase(const RoutineTiming& timing = {}) {
  PlayedCase c;
  const robot::RobotModel& model = st::BundledCase().robot.model;
  const space::Routine* found = c.ds.FindRoutine("tap-phrase-a");
  EXPECT_NE(found, nullptr);
  c.routine = *found;
  auto keyposes = TimedKeyposes(c.ds, model, c.routine, timing);
  EXPECT_TRUE(keyposes.ok()) << keyposes.error().ToString();
  auto played = playback::PlanAndPlay(model, std::move(*keyposes), {}, {});
  EXPECT_TRUE(played.ok()) << played.error().ToString();
  c.played = std::move(*played);
  return c;
}

// A demonstration read back as a trajectory on `grid`'s time grid, linear between its poses,
// shifted back by the export's lead-in.
motion::JointTrajectory AsTrajectory(const space::Demonstration& d, const robot::RobotModel& model,
                                     const motion::JointTrajectory& grid, double lead_in) {
  std::vector<Eigen::VectorXd> poses;
  for (const space::DemoPose& p : d.poses) {
    Eigen::VectorXd q = model.ZeroConfiguration();
    for (std::size_t c = 0; c < d.joints.size(); ++c)
      q[*model.FindPosition(d.joints[c])] = p.values[c];
    model.ApplyMimic(&q);
    poses.push_back(q);
  }
  motion::JointTrajectory t;
  t.t0 = grid.t0;
  t.dt = grid.dt;
  t.q.resize(grid.q.rows(), grid.q.cols());
  std::size_t k = 0;
  for (Eigen::Index s = 0; s < grid.samples(); ++s) {
    const double time = grid.t0 + grid.dt * static_cast<double>(s) + lead_in;
    while (k + 2 < d.poses.size() && d.poses[k + 1].time <= time) ++k;
    const double t0 = d.poses[k].time, t1 = d.poses[k + 1].time;
    const double w = std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
    t.q.col(s) = (1 - w) * poses[k] + w * poses[k + 1];
  }
  return t;
}

TEST(PlayedRoutineTest, SamplesTheTrajectoryAtTheRateAndEndsOnItsLastSample) {
  PlayedCase c = PlayTapPhrase();
  const motion::JointTrajectory& traj = c.played.plan.trajectory;
  auto m = SampleTrajectory(c.ds, st::BundledCase().robot.model, traj, 25, "tap");
  ASSERT_TRUE(m.ok()) << m.error().ToString();
  ASSERT_GE(m->times.size(), 3u);
  EXPECT_DOUBLE_EQ(m->times.front(), traj.t0);
  EXPECT_NEAR(m->times[1] - m->times[0], 0.04, 1e-12);
  EXPECT_NEAR(m->times.back(), traj.t0 + traj.duration(), 1e-12);
  EXPECT_EQ(m->values.front().size(), c.ds.joints().size());
}

TEST(PlayedRoutineTest, ExportedMotionReadBackDancesAndTracksThePlannedTrajectory) {
  // What play dances, written as Webots .motion at 25 Hz, read back by the demonstration
  // reader and danced again: it stays up and follows the plan.
  const space::testing::Bundled& b = st::BundledCase();
  const robot::RobotModel& model = b.robot.model;
  PlayedCase c = PlayTapPhrase();
  ASSERT_FALSE(c.played.report.fell) << c.played.report.fall_reason;
  const motion::JointTrajectory& plan = c.played.plan.trajectory;
  auto motion = SampleTrajectory(c.ds, model, plan, 25, c.routine.name);
  ASSERT_TRUE(motion.ok());
  const space::ExportOptions options;  // 1 s lead-in
  auto text = space::WriteWebotsMotion(c.ds, *motion, options);
  ASSERT_TRUE(text.ok()) << text.error().ToString();
  auto demo = space::ParseWebotsMotion(*text, "played.motion", model, b.definition);
  ASSERT_TRUE(demo.ok()) << demo.error().ToString();
  ASSERT_EQ(demo->poses.size(), motion->times.size());

  // Joint RMS (degrees) over the space's angle joints and every planned sample.
  const motion::JointTrajectory back = AsTrajectory(*demo, model, plan, options.lead_in);
  double sum = 0, worst = 0;
  long n = 0;
  for (const space::JointDomain& k : c.ds.joints()) {
    if (k.unit != space::Unit::kDegree) continue;
    const int i = *model.FindPosition(k.name);
    for (Eigen::Index s = 0; s < plan.samples(); ++s) {
      const double e = (back.q(i, s) - plan.q(i, s)) * kDeg;
      sum += e * e;
      worst = std::max(worst, std::abs(e));
      ++n;
    }
  }
  const double rms = std::sqrt(sum / static_cast<double>(n));
  RecordProperty("joint_rms_deg", std::to_string(rms));
  RecordProperty("joint_max_deg", std::to_string(worst));
  EXPECT_LT(rms, 0.2) << "max " << worst << " deg";  // measured 0.05 RMS, 0.31 at worst
  EXPECT_LT(worst, 1.0);

  // Danced from the file alone, no planning: stays up.
  auto feet = balance::FindFeet(model);
  ASSERT_TRUE(feet.ok());
  auto again = playback::Play(model, *feet, back);
  ASSERT_TRUE(again.ok()) << again.error().ToString();
  EXPECT_FALSE(again->fell) << again->fall_reason << " at " << again->fall_time;
  EXPECT_FALSE(again->exploded);
  // Balance as the plan had it (its COM leaves the feet for a moment as a foot taps).
  EXPECT_NEAR(again->min_com_margin, c.played.report.min_com_margin, 0.01);
  EXPECT_NEAR(again->min_zmp_margin, c.played.report.min_zmp_margin, 0.01);
}

TEST(PlayedRoutineTest, NotesSayHowItWasTimedAndWhatBulletFound) {
  RoutineTiming timing;
  timing.bpm = 100;
  PlayedCase c = PlayTapPhrase(timing);
  const std::vector<std::string> notes = PlayedNotes(c.ds, c.routine, timing, 25, c.played);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_THAT(notes[0], HasSubstr("on 100 BPM, sampled at 25 Hz"));
  EXPECT_THAT(notes[1], HasSubstr(c.played.report.fell ? "FELL" : "stayed up"));
  EXPECT_THAT(notes[1], HasSubstr("min ZMP margin"));
  // Retimed on the tempo: keyposes 0.6 s apart.
  const motion::JointTrajectory& t = c.played.plan.trajectory;
  EXPECT_NEAR(t.duration(), 0.6 * static_cast<double>(c.routine.steps.size() - 1), 0.011);
}

TEST(PlayedRoutineTest, ChoregrapheAndNaoqiCarryTheNotes) {
  PlayedCase c = PlayTapPhrase();
  auto m = SampleTrajectory(c.ds, st::BundledCase().robot.model, c.played.plan.trajectory, 25,
                            c.routine.name);
  ASSERT_TRUE(m.ok());
  m->notes = {"a -- note", "second"};
  auto files = space::WriteChoregrapheProject(c.ds, *m);
  ASSERT_TRUE(files.ok()) << files.error().ToString();
  EXPECT_THAT(files->back().text, HasSubstr("<!-- a - note -->"));
  auto script = space::WriteNaoqiScript(c.ds, *m);
  ASSERT_TRUE(script.ok());
  EXPECT_THAT(*script, HasSubstr("\nsecond\n"));
}

TEST(PlayedRoutineTest, ReadBeatsNamesTheBadWord) {
  const auto path = std::filesystem::temp_directory_path() / "odori_played_routine_beats.txt";
  std::ofstream(path) << "# beats\n0.5, 1.0\n1.5 soon\n";
  auto bad = ReadBeats(path.string());
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error().ToString(), HasSubstr(":3"));
  EXPECT_THAT(bad.error().ToString(), HasSubstr("'soon' is not a time"));
  std::ofstream(path) << "0.5, 1.0\n1.5\n";
  auto good = ReadBeats(path.string());
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, (std::vector<double>{0.5, 1.0, 1.5}));
  std::filesystem::remove(path);
}

TEST(PlayedRoutineTest, TooFewBeatsNamesWhereTheBeatsCameFrom) {
  space::DanceSpace ds = st::LearnedBundledSpace();
  const robot::RobotModel& model = st::BundledCase().robot.model;
  const space::Routine* routine = ds.FindRoutine("tap-phrase-a");
  ASSERT_NE(routine, nullptr);
  RoutineTiming timing;
  timing.beats = {0.5, 1.0};
  timing.beats_source = "song.mp3";
  timing.beats_from_music = true;
  auto tracked = TimedKeyposes(ds, model, *routine, timing);
  ASSERT_FALSE(tracked.ok());
  EXPECT_EQ(tracked.error().where, "beats tracked in the music song.mp3");
  EXPECT_THAT(tracked.error().message, HasSubstr("there are 2"));
  timing.beats_from_music = false;
  timing.beats_source = "beats.txt";
  auto from_file = TimedKeyposes(ds, model, *routine, timing);
  ASSERT_FALSE(from_file.ok());
  EXPECT_EQ(from_file.error().where, "beats file beats.txt");
}

}  // namespace
}  // namespace odori::app
