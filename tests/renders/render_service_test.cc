#include "renders/render_service.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "tests/sim/robot/test_robot.h"

namespace odori::renders {
namespace {

using robot::testing::Nao;
using ::testing::HasSubstr;

RenderJob Job(double head_yaw_deg) {
  RenderJob job;
  job.robot_key = "nao";
  job.model = &Nao();
  job.q = Nao().ZeroConfiguration();
  for (int i = 0; i < Nao().num_positions(); ++i) {
    const robot::Joint& j = Nao().joints()[Nao().position_joints()[i]];
    job.q[i] = std::clamp(0.0, j.lower, j.upper);
  }
  job.q[*Nao().FindPosition("HeadYaw")] = head_yaw_deg * std::numbers::pi / 180.0;
  job.view.settings.width = 256;
  job.view.settings.height = 256;
  return job;
}

std::unique_ptr<RenderService> Service(int workers) {
  auto s = RenderService::Start({workers, 64u << 20});
  EXPECT_TRUE(s.ok()) << s.error().ToString();
  return std::move(*s);
}

TEST(RenderServiceTest, CacheReturnsTheSameImageWithoutRenderingAgain) {
  auto service = Service(1);
  auto first = service->Submit(Job(10)).get();
  ASSERT_TRUE(first.ok()) << first.error().ToString();
  EXPECT_FALSE(first->from_cache);
  EXPECT_EQ(service->metrics().rendered, 1u);
  auto second = service->Submit(Job(10)).get();
  ASSERT_TRUE(second.ok());
  EXPECT_TRUE(second->from_cache);
  EXPECT_EQ(second->bytes, first->bytes);  // the very same bytes, shared
  const RenderMetrics m = service->metrics();
  EXPECT_EQ(m.rendered, 1u);
  EXPECT_EQ(m.cache_hits, 1u);
  EXPECT_EQ(m.cache_entries, 1u);
  // Another posture, another picture.
  auto other = service->Submit(Job(20)).get();
  ASSERT_TRUE(other.ok());
  EXPECT_FALSE(other->from_cache);
  EXPECT_NE(*other->bytes, *first->bytes);
  EXPECT_EQ(service->metrics().rendered, 2u);
}

TEST(RenderServiceTest, AVideosFramesAreHandedBackButNotCached) {
  auto service = Service(1);
  ASSERT_TRUE(service->Submit(Job(10)).get().ok());
  RenderJob frame = Job(10);
  frame.raw = true;
  for (int k = 0; k < 2; ++k) {
    auto drawn = service->Submit(frame).get();
    ASSERT_TRUE(drawn.ok()) << drawn.error().ToString();
    ASSERT_TRUE(drawn->pixels);
    EXPECT_FALSE(drawn->from_cache);
  }
  const RenderMetrics m = service->metrics();
  EXPECT_EQ(m.rendered, 3u) << "a frame asked for again is drawn again";
  EXPECT_EQ(m.cache_entries, 1u) << "only the picture is kept";
}

TEST(RenderServiceTest, EachWorkerDrawsInAProcessOfItsOwnUnlessAskedNotTo) {
  EXPECT_EQ(Service(2)->metrics().worker_processes, 2);
  RenderService::Options in_process;
  in_process.workers = 1;
  in_process.worker_processes = false;
  auto service = RenderService::Start(in_process);
  ASSERT_TRUE(service.ok());
  EXPECT_EQ((*service)->metrics().worker_processes, 0);
  EXPECT_TRUE((*service)->Submit(Job(10)).get().ok());
}

TEST(RenderServiceTest, SimultaneousRequestsForOnePictureDrawItOnce) {
  auto service = Service(2);
  std::vector<std::future<Result<RenderedImage>>> futures;
  for (int i = 0; i < 12; ++i) futures.push_back(service->Submit(Job(30)));
  std::shared_ptr<const std::vector<std::uint8_t>> bytes;
  for (auto& f : futures) {
    auto r = f.get();
    ASSERT_TRUE(r.ok());
    if (!bytes) bytes = r->bytes;
    EXPECT_EQ(*r->bytes, *bytes);
  }
  EXPECT_EQ(service->metrics().rendered, 1u);
  EXPECT_EQ(service->metrics().cache_hits, 11u);
}

TEST(RenderServiceTest, WorkersDrawIdenticalPicturesForIdenticalInputs) {
  // Two services, different threads and contexts: the same posture gives the same bytes.
  auto a = Service(2);
  auto b = Service(1);
  auto ra = a->Submit(Job(-15)).get();
  auto rb = b->Submit(Job(-15)).get();
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(*ra->bytes, *rb->bytes);
}

TEST(RenderServiceTest, BadJobsFailWithAMessageAndAreNotCached) {
  auto service = Service(1);
  RenderJob bad = Job(0);
  bad.q[*Nao().FindPosition("HeadPitch")] = 3.0;
  auto r = service->Submit(bad).get();
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(), HasSubstr("HeadPitch"));
  EXPECT_EQ(service->metrics().failed, 1u);
  EXPECT_EQ(service->metrics().cache_entries, 0u);
  // The service goes on serving.
  EXPECT_TRUE(service->Submit(Job(5)).get().ok());
}

TEST(RenderServiceTest, CacheStaysWithinItsBudget) {
  auto first = Service(1)->Submit(Job(1)).get();  // measure one picture's size
  ASSERT_TRUE(first.ok());
  const std::size_t one = first->bytes->size();
  auto s = RenderService::Start({1, one * 2 + one / 2});
  ASSERT_TRUE(s.ok());
  for (int i = 0; i < 6; ++i) ASSERT_TRUE((*s)->Submit(Job(i)).get().ok());
  const RenderMetrics m = (*s)->metrics();
  EXPECT_LE(m.cache_bytes, one * 2 + one / 2 + one / 4);
  EXPECT_LE(m.cache_entries, 3u);
  // The most recent picture is still cached, the oldest is not.
  EXPECT_TRUE((*s)->Submit(Job(5)).get()->from_cache);
  EXPECT_FALSE((*s)->Submit(Job(0)).get()->from_cache);
}

}  // namespace
}  // namespace odori::renders
