// The routine showcase dances routines in Bullet on threads of its own, hands them out in the
// order they were asked for, and keeps what it saw within a budget, forgetting the least
// recently asked for first.
#include "server/service/routine_showcase.h"

#include <gtest/gtest.h>

#include <future>
#include <mutex>
#include <nlohmann/json.hpp>

#include "renders/render_service.h"
#include "server/session/routine_rounds.h"
#include "server/space/robot_pose.h"
#include "tests/server/space/test_space.h"

namespace odori::service {
namespace {

class RoutineShowcaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const space::DanceSpace s = space::testing::LearnedBundledSpace();
    const session::Genome steps{s.postures()[0].id, s.postures()[1].id};
    auto keyposes = space::RoutineKeyposes(s, *model_, session::DancedRoutine(steps, 0.6, "r"));
    ASSERT_TRUE(keyposes.ok()) << keyposes.error().ToString();
    keyposes_ = std::move(*keyposes);
  }

  // Asks for a routine under `key` and waits for what the showcase saw.
  Result<RoutineShowing> Show(RoutineShowcase* showcase, const std::string& key,
                              RoutineShowcase::Wanted wanted = RoutineShowcase::Wanted::kVideo) {
    std::promise<Result<RoutineShowing>> seen;
    showcase->Submit(
        {key, key, "space", model_, keyposes_},
        [&](const Result<RoutineShowing>& r) { seen.set_value(r); }, wanted);
    return seen.get_future().get();
  }

  // One renderer in this process: enough for 64x64 videos.
  static Result<std::unique_ptr<renders::RenderService>> OneRenderer() {
    renders::RenderService::Options one;
    one.workers = 1;
    one.worker_processes = false;
    return renders::RenderService::Start(one);
  }

  // From the first posture to one with `joint` at `value` in `seconds`, held for 2 s.
  std::vector<robot::Keypose> Move(const std::string& joint, double value, double seconds) const {
    Eigen::VectorXd q = keyposes_.front().q;
    q[*model_->FindPosition(joint)] = value;
    return {{0.0, keyposes_.front().q}, {seconds, q}, {seconds + 2.0, q}};
  }

  const robot::RobotModel* model_ = &space::testing::BundledCase().robot.model;
  std::vector<robot::Keypose> keyposes_;
};

TEST_F(RoutineShowcaseTest, WithoutRenderingItStillDancesAndSaysWhetherTheRobotFell) {
  RoutineShowcase showcase(nullptr, 64, 64, 12.0);
  const auto shown = Show(&showcase, "a");
  ASSERT_TRUE(shown.ok()) << shown.error().ToString();
  EXPECT_TRUE(shown->webp.empty()) << "no video without a render service";
  const auto report = nlohmann::json::parse(shown->report_json);
  EXPECT_EQ(report["result"]["fell"].get<bool>(), shown->fell);
  // A routine that stays up has no reason to have fallen.
  EXPECT_EQ(shown->fell, !shown->fall_reason.empty()) << shown->fall_reason;
  EXPECT_EQ(showcase.stats().danced, 1u);
}

TEST_F(RoutineShowcaseTest, ItKeepsWhatItSawWithinItsBudgetAndDancesAForgottenRoutineAgain) {
  // A budget of one byte keeps only the routine shown last.
  RoutineShowcase showcase(nullptr, 64, 64, 12.0, 1);
  ASSERT_TRUE(Show(&showcase, "a").ok());
  ASSERT_TRUE(Show(&showcase, "a").ok());
  EXPECT_EQ(showcase.stats().danced, 1u) << "asked again, it is kept";
  EXPECT_EQ(showcase.stats().kept, 1u);
  ASSERT_TRUE(Show(&showcase, "b").ok());
  EXPECT_EQ(showcase.stats().kept, 1u) << "b pushed a out";
  const auto again = Show(&showcase, "a");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(showcase.stats().danced, 3u) << "a was forgotten and danced again";

  RoutineShowcase roomy(nullptr, 64, 64, 12.0);
  ASSERT_TRUE(Show(&roomy, "a").ok());
  ASSERT_TRUE(Show(&roomy, "b").ok());
  ASSERT_TRUE(Show(&roomy, "a").ok());
  EXPECT_EQ(roomy.stats().danced, 2u);
  EXPECT_EQ(roomy.stats().kept, 2u);
  EXPECT_GT(roomy.stats().kept_bytes, 0u);
}

TEST_F(RoutineShowcaseTest, ItAnswersTheDanceBeforeDrawingAndDrawingChangesNothingDanced) {
  auto renders = OneRenderer();
  ASSERT_TRUE(renders.ok()) << renders.error().ToString();
  RoutineShowcase drawing(renders->get(), 64, 64, 12.0);
  const auto danced = Show(&drawing, "a", RoutineShowcase::Wanted::kDance);
  ASSERT_TRUE(danced.ok()) << danced.error().ToString();
  // What physics showed is the same whether or not a video is drawn after it.
  RoutineShowcase bare(nullptr, 64, 64, 12.0);
  const auto plain = Show(&bare, "a");
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(danced->fell, plain->fell);
  EXPECT_EQ(danced->fall_time, plain->fall_time);
  nlohmann::json seen = nlohmann::json::parse(danced->report_json)["result"];
  nlohmann::json seen_bare = nlohmann::json::parse(plain->report_json)["result"];
  seen.erase("wall_s");  // the one figure that is the machine's
  seen_bare.erase("wall_s");
  EXPECT_EQ(seen, seen_bare);
  // The video comes from the same dance.
  const auto video = Show(&drawing, "a");
  ASSERT_TRUE(video.ok()) << video.error().ToString();
  EXPECT_FALSE(video->webp.empty());
  EXPECT_EQ(video->report_json, danced->report_json);
  EXPECT_EQ(drawing.stats().danced, 1u);
  // Asked for again, both are kept.
  EXPECT_FALSE(Show(&drawing, "a", RoutineShowcase::Wanted::kDance)->webp.empty());
  EXPECT_EQ(drawing.stats().danced, 1u);
}

TEST_F(RoutineShowcaseTest, DancersHandRoutinesOutInTheOrderTheyWereSubmitted) {
  // A long routine first, then short ones: three dancers finish the short ones first, and
  // those waiting still hear in submission order (what a session is given does not depend
  // on which dance ended first).
  RoutineShowcase showcase(nullptr, 64, 64, 12.0, std::size_t{256} << 20, 3);
  std::vector<robot::Keypose> slow = keyposes_;
  for (robot::Keypose& k : slow) k.time *= 12.0;
  std::mutex mutex;
  std::vector<std::string> heard;
  std::promise<void> all;
  const std::vector<std::string> keys{"long", "short-1", "short-2", "short-3"};
  for (const std::string& key : keys)
    showcase.Submit(
        {key, key, "space", model_, key == "long" ? slow : keyposes_},
        [&, key](const Result<RoutineShowing>& r) {
          // Not ASSERT: on the showcase's thread it would skip the count the test waits for.
          EXPECT_TRUE(r.ok()) << r.error().ToString();
          std::lock_guard lock(mutex);
          heard.push_back(key);
          if (heard.size() == keys.size()) all.set_value();
        },
        RoutineShowcase::Wanted::kDance);
  all.get_future().get();
  EXPECT_EQ(heard, keys);
  EXPECT_EQ(showcase.stats().danced, 4u);
}

TEST_F(RoutineShowcaseTest, ARoutineThatFellIsDrawnOnlyForWhoWaitsForItsVideo) {
  auto renders = OneRenderer();
  ASSERT_TRUE(renders.ok()) << renders.error().ToString();
  RoutineShowcase showcase(renders->get(), 64, 64, 12.0);
  // Tipping forward on its ankles in 0.3 s: the robot falls.
  const std::vector<robot::Keypose> falling = Move("LAnklePitch", 0.9, 0.3);
  const auto check = [&](RoutineShowcase::Wanted wanted) {
    std::promise<Result<RoutineShowing>> seen;
    showcase.Submit(
        {"tips", "tips", "space", model_, falling},
        [&](const Result<RoutineShowing>& r) { seen.set_value(r); }, wanted);
    return seen.get_future().get();
  };
  const auto danced = check(RoutineShowcase::Wanted::kDance);
  ASSERT_TRUE(danced.ok()) << danced.error().ToString();
  ASSERT_TRUE(danced->fell);
  // Asked only whether it stands, it is not drawn: a routine that fell is shown to nobody.
  const auto again = check(RoutineShowcase::Wanted::kDance);
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again->webp.empty());
  EXPECT_EQ(showcase.stats().danced, 1u);
  EXPECT_EQ(showcase.stats().render_seconds, 0.0);
  // Asked for its video, it is danced again and drawn, the same dance.
  const auto video = check(RoutineShowcase::Wanted::kVideo);
  ASSERT_TRUE(video.ok()) << video.error().ToString();
  EXPECT_FALSE(video->webp.empty());
  EXPECT_EQ(video->fall_time, danced->fall_time);
  EXPECT_EQ(showcase.stats().danced, 2u);
  EXPECT_FALSE(check(RoutineShowcase::Wanted::kDance)->webp.empty()) << "kept, drawn";
}

}  // namespace
}  // namespace odori::service
