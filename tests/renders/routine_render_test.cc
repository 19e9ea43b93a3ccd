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

TEST(RoutineRenderTest, KeyposesAreSampledLinearly) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(2), b(2), c(2);
  b << 10, -4;
  c << 10, 0;
  auto frames = SampleKeyposes({{0.0, a}, {1.0, b}, {1.5, c}}, 4.0);
  ASSERT_TRUE(frames.ok());
  ASSERT_EQ(frames->size(), 7u);  // t = 0, .25, .5, .75, 1, 1.25, 1.5
  EXPECT_NEAR((*frames)[1][0], 2.5, 1e-12);
  EXPECT_NEAR((*frames)[2][1], -2.0, 1e-12);
  EXPECT_NEAR((*frames)[4][0], 10.0, 1e-12);
  EXPECT_NEAR((*frames)[5][1], -2.0, 1e-12);
  EXPECT_NEAR((*frames)[6][1], 0.0, 1e-12);
  EXPECT_FALSE(SampleKeyposes({{1.0, a}, {1.0, b}}, 4.0).ok());
  EXPECT_FALSE(SampleKeyposes({}, 4.0).ok());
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
  auto frames =
      RenderRoutineVideo(*service, "nao", Nao(), {{0.0, Pose(-40)}, {1.0, Pose(40)}},
                         SmallVideo(10.0), writer->get(), [&](int done, int) { reported = done; });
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
  auto frames = RenderRoutineVideo(*service, "nao", Nao(), {{0.0, Pose(0)}, {1.0, Pose(30)}},
                                   SmallVideo(5.0), writer->get());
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
  auto frames = RenderRoutineVideo(*service, "nao", Nao(), {{0.0, Pose(0)}, {1.0, bad}},
                                   SmallVideo(10.0), writer->get());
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
