#include "renders/routine_render.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <opencv2/videoio.hpp>

#include "renders/image_io.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::renders {
namespace {

using robot::testing::Nao;
using ::testing::HasSubstr;

Eigen::VectorXd Pose(double head_yaw_deg) {
  Eigen::VectorXd q = Nao().ZeroConfiguration();
  for (int i = 0; i < Nao().num_positions(); ++i) {
    const robot::Joint& j = Nao().joints()[Nao().position_joints()[i]];
    q[i] = std::clamp(0.0, j.lower, j.upper);
  }
  q[*Nao().FindPosition("HeadYaw")] = head_yaw_deg * std::numbers::pi / 180.0;
  return q;
}

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("odori-video-" + std::to_string(::getpid()) + "-" + name);
}

// Head yaw turning from `from` to `to` degrees over `count` frames.
std::vector<VideoFrame> Turn(double from, double to, int count) {
  std::vector<VideoFrame> frames;
  for (int f = 0; f < count; ++f)
    frames.push_back({Pose(from + (to - from) * f / (count - 1)), {}});
  return frames;
}

TEST(RoutineRenderTest, SimulatedFramesKeepTheirRootPose) {
  SceneOptions options;
  options.root_pose = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0, 1.0));
  auto lifted = BuildScene(Nao(), Pose(0), options);
  auto standing = BuildScene(Nao(), Pose(0));
  ASSERT_TRUE(lifted.ok() && standing.ok());
  EXPECT_NEAR(standing->bounds.min().z(), 0.0, 1e-9);
  EXPECT_GT(lifted->bounds.min().z(), 0.5);  // a torso 1 m up has its feet well off the floor
  EXPECT_NEAR(lifted->X_WRoot.translation().x(), 0.5, 1e-12);
  RenderJob a, b;
  a.q = b.q = Pose(0);
  b.view.scene.root_pose = options.root_pose;
  EXPECT_NE(RenderService::CacheKey(a), RenderService::CacheKey(b));
}

std::unique_ptr<RenderService> Service() {
  auto s = RenderService::Start({2, 16u << 20});
  EXPECT_TRUE(s.ok());
  return std::move(*s);
}

RoutineVideo SmallVideo(double fps) {
  RoutineVideo v;
  v.settings.width = 160;
  v.settings.height = 120;
  v.fps = fps;
  return v;
}

TEST(RoutineRenderTest, Mp4HasEveryFrame) {
  auto service = Service();
  const auto path = Temp("turn.mp4");
  auto writer = VideoWriter::Open(path, VideoFormat::kMp4, 160, 120, 10.0);
  ASSERT_TRUE(writer.ok()) << writer.error().ToString();
  int reported = 0;
  auto frames = RenderVideo(*service, "nao", Nao(), Turn(-40, 40, 11), SmallVideo(10.0),
                            writer->get(), [&](int done, int) { reported = done; });
  ASSERT_TRUE(frames.ok()) << frames.error().ToString();
  EXPECT_EQ(*frames, 11);
  EXPECT_EQ(reported, 11);
  cv::VideoCapture in(path.string());
  ASSERT_TRUE(in.isOpened());
  int read = 0;
  cv::Mat frame;
  while (in.read(frame)) {
    EXPECT_EQ(frame.cols, 160);
    ++read;
  }
  EXPECT_EQ(read, 11);
  std::filesystem::remove(path);
}

TEST(RoutineRenderTest, AnimatedWebpIsWritten) {
  auto service = Service();
  const auto path = Temp("turn.webp");
  auto writer = VideoWriter::Open(path, VideoFormat::kAnimatedWebp, 160, 120, 5.0);
  ASSERT_TRUE(writer.ok());
  auto frames = RenderVideo(*service, "nao", Nao(), Turn(0, 30, 6), SmallVideo(5.0), writer->get());
  ASSERT_TRUE(frames.ok());
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(bytes.substr(0, 4), "RIFF");
  EXPECT_EQ(bytes.substr(8, 4), "WEBP");
  EXPECT_NE(bytes.find("ANIM"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(RoutineRenderTest, FailuresLeaveNoFile) {
  EXPECT_FALSE(VideoWriter::Open("/nonexistent/dir/x.mp4", VideoFormat::kMp4, 160, 120, 10).ok());
  EXPECT_FALSE(VideoWriter::Open(Temp("odd.mp4"), VideoFormat::kMp4, 161, 120, 10).ok());
  EXPECT_FALSE(VideoWriter::Open(Temp("fps.mp4"), VideoFormat::kMp4, 160, 120, 0).ok());
  // A routine with an impossible pose fails before anything is written.
  auto service = Service();
  const auto path = Temp("bad.mp4");
  auto writer = VideoWriter::Open(path, VideoFormat::kMp4, 160, 120, 10.0);
  ASSERT_TRUE(writer.ok());
  Eigen::VectorXd bad = Pose(0);
  bad[*Nao().FindPosition("HeadPitch")] = 2.0;
  auto frames = RenderVideo(*service, "nao", Nao(), {{Pose(0), {}}, {bad, {}}}, SmallVideo(10.0),
                            writer->get());
  ASSERT_FALSE(frames.ok());
  EXPECT_THAT(frames.error().ToString(), HasSubstr("HeadPitch"));
  writer->reset();
  EXPECT_FALSE(std::filesystem::exists(path));
  for (const auto& e : std::filesystem::directory_iterator(path.parent_path()))
    EXPECT_THAT(e.path().filename().string(), ::testing::Not(HasSubstr("bad.mp4")));
}

TEST(ImageGridTest, CellsAreLaidOutInRows) {
  Image cell;
  cell.width = 10;
  cell.height = 8;
  cell.rgb.assign(10 * 8 * 3, 0);
  const Image grid = Grid({cell, cell, cell, cell, cell}, 3, 2);
  EXPECT_EQ(grid.width, 3 * 10 + 4 * 2);
  EXPECT_EQ(grid.height, 2 * 8 + 3 * 2);
  EXPECT_EQ(grid.pixel(2, 2)[0], 0);      // first cell
  EXPECT_EQ(grid.pixel(0, 0)[0], 230);    // the gap
  EXPECT_EQ(grid.pixel(30, 15)[0], 230);  // no sixth cell
}

}  // namespace
}  // namespace odori::renders
