#include "renders/render_process.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "renders/render_wire.h"
#include "renders/renderer.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::renders {
namespace {

using robot::testing::Nao;
using ::testing::HasSubstr;

Scene RaisedArmScene() {
  Eigen::VectorXd q = Nao().ZeroConfiguration();
  for (int i = 0; i < Nao().num_positions(); ++i) {
    const robot::Joint& j = Nao().joints()[Nao().position_joints()[i]];
    q[i] = std::clamp(0.0, j.lower, j.upper);
  }
  q[*Nao().FindPosition("LShoulderPitch")] = -1.2;
  SceneOptions options;
  options.highlight_joints = {"LShoulderPitch"};
  auto scene = BuildScene(Nao(), q, options);
  EXPECT_TRUE(scene.ok()) << scene.error().ToString();
  return *scene;
}

RenderSettings Small() {
  RenderSettings s;
  s.width = 160;
  s.height = 120;
  return s;
}

TEST(RenderWireTest, ARequestComesBackAsItWasSent) {
  const Scene scene = RaisedArmScene();
  Camera camera;
  camera.position = {1.0, 2.0, 3.0};
  camera.fov_y_deg = 41.5;
  RenderSettings settings = Small();
  settings.antialiasing = Antialiasing::kNone;
  settings.shadow = false;
  auto decoded = DecodeRenderRequest(EncodeRenderRequest(scene, camera, settings));
  ASSERT_TRUE(decoded.ok()) << decoded.error().ToString();
  EXPECT_EQ(decoded->settings.width, 160);
  EXPECT_EQ(decoded->settings.antialiasing, Antialiasing::kNone);
  EXPECT_FALSE(decoded->settings.shadow);
  EXPECT_EQ(decoded->camera.position, camera.position);
  EXPECT_EQ(decoded->camera.fov_y_deg, 41.5);
  EXPECT_EQ(decoded->scene.bounds.min(), scene.bounds.min());
  EXPECT_EQ(decoded->scene.bounds.max(), scene.bounds.max());
  ASSERT_EQ(decoded->scene.items.size(), scene.items.size());
  for (std::size_t i = 0; i < scene.items.size(); ++i) {
    EXPECT_EQ(decoded->scene.items[i].kind, scene.items[i].kind);
    EXPECT_EQ(decoded->scene.items[i].X_WS, scene.items[i].X_WS);
    EXPECT_EQ(decoded->scene.items[i].color, scene.items[i].color);
    EXPECT_EQ(decoded->scene.items[i].highlighted, scene.items[i].highlighted);
  }
  EXPECT_EQ(decoded->scene.markers, scene.markers);
}

TEST(RenderWireTest, TruncatedOrPaddedRequestsAreRefused) {
  const std::vector<std::uint8_t> bytes = EncodeRenderRequest(RaisedArmScene(), {}, Small());
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{40}, bytes.size() - 1}) {
    auto r = DecodeRenderRequest(std::span(bytes).first(cut));
    EXPECT_FALSE(r.ok()) << "cut at " << cut;
  }
  std::vector<std::uint8_t> padded = bytes;
  padded.push_back(0);
  auto r = DecodeRenderRequest(padded);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("bytes after"));
}

TEST(RenderWireTest, RepliesCarryPicturesAndErrors) {
  int fds[2];
  ASSERT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
  Image image;
  image.width = 4;
  image.height = 2;
  for (int i = 0; i < 24; ++i) image.rgb.push_back(static_cast<std::uint8_t>(i * 10));
  ASSERT_TRUE(SendRenderReply(fds[0], image).ok());
  ASSERT_TRUE(SendRenderReply(fds[0], Result<Image>(Error{"size", "too small"})).ok());
  auto got = ReceiveRenderReply(fds[1]);
  ASSERT_TRUE(got.ok()) << got.error().ToString();
  EXPECT_EQ(got->width, 4);
  EXPECT_EQ(got->rgb, image.rgb);
  auto error = ReceiveRenderReply(fds[1]);
  ASSERT_FALSE(error.ok());
  EXPECT_EQ(error.error().where, "size");
  EXPECT_EQ(error.error().message, "too small");
  ::close(fds[0]);
  auto closed = ReceiveRenderReply(fds[1]);
  ASSERT_FALSE(closed.ok());
  EXPECT_THAT(closed.error().message, HasSubstr("closed"));
  ::close(fds[1]);
}

TEST(RenderProcessTest, DrawsTheSamePixelsAsARendererInThisProcess) {
  auto process = RenderProcess::Start({});
  ASSERT_TRUE(process.ok()) << process.error().ToString();
  EXPECT_GT((*process)->pid(), 0);
  EXPECT_NE((*process)->pid(), ::getpid());
  auto local = Renderer::Create();
  ASSERT_TRUE(local.ok()) << local.error().ToString();
  const Scene scene = RaisedArmScene();
  const Camera camera = PresetCamera(View::kThreeQuarter, scene.bounds, 4.0 / 3.0);
  auto there = (*process)->Render(scene, camera, Small());
  auto here = (*local)->Render(scene, camera, Small());
  ASSERT_TRUE(there.ok()) << there.error().ToString();
  ASSERT_TRUE(here.ok()) << here.error().ToString();
  EXPECT_EQ(there->width, 160);
  EXPECT_EQ(there->height, 120);
  EXPECT_TRUE(there->rgb == here->rgb) << "the worker's picture differs from this process's";
}

TEST(RenderProcessTest, RendererErrorsComeBackAsTheyAre) {
  auto process = RenderProcess::Start({});
  ASSERT_TRUE(process.ok()) << process.error().ToString();
  RenderSettings tiny = Small();
  tiny.width = 8;
  auto r = (*process)->Render(RaisedArmScene(), {}, tiny);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "size");
  EXPECT_THAT(r.error().message, HasSubstr("8x120"));
  // The worker is still there for the next picture.
  EXPECT_TRUE((*process)->Render(RaisedArmScene(), {}, Small()).ok());
}

TEST(RenderProcessTest, AWorkerThatDiesIsReportedAndReplaced) {
  auto process = RenderProcess::Start({});
  ASSERT_TRUE(process.ok()) << process.error().ToString();
  const pid_t first = (*process)->pid();
  ASSERT_EQ(::kill(first, SIGKILL), 0);
  auto r = (*process)->Render(RaisedArmScene(), {}, Small());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().where, "render worker");
  EXPECT_THAT(r.error().message, HasSubstr("killed"));
  EXPECT_THAT(r.error().message, HasSubstr("a new one is ready"));
  EXPECT_NE((*process)->pid(), first);
  auto again = (*process)->Render(RaisedArmScene(), {}, Small());
  EXPECT_TRUE(again.ok()) << again.error().ToString();
}

TEST(RenderProcessTest, AStuckWorkerIsKilledAndReplaced) {
  // A "worker" that says it is ready and then never answers.
  const std::filesystem::path stuck =
      std::filesystem::temp_directory_path() / ("odori-stuck-worker-" + std::to_string(::getpid()));
  {
    std::ofstream f(stuck);
    f << "#!/bin/sh\nprintf '\\000\\000\\000\\000\\000\\000\\000\\000' >&3\nexec sleep 600\n";
  }
  std::filesystem::permissions(stuck, std::filesystem::perms::owner_all);
  RenderProcess::Options options;
  options.program = stuck;
  options.answer_timeout = std::chrono::milliseconds(200);
  auto process = RenderProcess::Start(options);
  ASSERT_TRUE(process.ok()) << process.error().ToString();
  const pid_t first = (*process)->pid();
  auto r = (*process)->Render(RaisedArmScene(), {}, Small());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("answered nothing for 200 ms"));
  EXPECT_THAT(r.error().message, HasSubstr("a new one is ready"));
  EXPECT_NE((*process)->pid(), first);
  EXPECT_NE(::kill(first, 0), 0) << "the stuck worker is gone";
  process->reset();
  std::filesystem::remove(stuck);
}

TEST(RenderProcessTest, AMissingProgramIsNamed) {
  RenderProcess::Options options;
  options.program = "/nonexistent/odori-render-worker";
  auto r = RenderProcess::Start(options);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(), HasSubstr("/nonexistent/odori-render-worker"));
}

TEST(RenderProcessTest, AProgramThatIsNotAWorkerIsRefused) {
  RenderProcess::Options options;
  options.program = "/bin/true";
  auto r = RenderProcess::Start(options);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(), HasSubstr("did not start"));
}

}  // namespace
}  // namespace odori::renders
