#include "renders/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <thread>

#include "renders/image_io.h"
#include "renders/posture_render.h"
#include "sim/robot/kinematics.h"
#include "tests/renders/shared_renderer.h"
#include "tests/sim/robot/test_robot.h"

namespace odori::renders {
namespace {

using robot::testing::Nao;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kW = 320, kH = 320;

// A standing NAO, arms down, every joint inside its limits.
Eigen::VectorXd Standing() {
  const robot::RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  for (int i = 0; i < nao.num_positions(); ++i) {
    const robot::Joint& j = nao.joints()[nao.position_joints()[i]];
    q[i] = std::clamp(0.0, j.lower, j.upper);
  }
  q[*nao.FindPosition("LShoulderPitch")] = 80 * kDeg;
  q[*nao.FindPosition("RShoulderPitch")] = 80 * kDeg;
  return q;
}

using testing::SharedRenderer;

struct Shot {
  Eigen::VectorXd q;
  Scene scene;
  Camera camera;
  Image image;
};

Shot Take(const Eigen::VectorXd& q, View view, bool floor = false) {
  Shot shot;
  shot.q = q;
  auto scene = BuildScene(Nao(), q);
  EXPECT_TRUE(scene.ok()) << scene.error().ToString();
  shot.scene = *scene;
  shot.camera = PresetCamera(view, shot.scene.bounds, static_cast<double>(kW) / kH);
  RenderSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.floor = floor;
  auto image = SharedRenderer().Render(shot.scene, shot.camera, settings);
  EXPECT_TRUE(image.ok()) << image.error().ToString();
  shot.image = *image;
  return shot;
}

// A pixel that is not the plain background (floor off): part of the robot.
bool IsRobot(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  const int d = std::abs(p[0] - 242) + std::abs(p[1] - 242) + std::abs(p[2] - 245);
  return d > 24;
}

// Silhouette bounds: first and last rows and columns holding robot pixels.
struct Bounds {
  int top = -1, bottom = -1, left = 1 << 30, right = -1;
  int count = 0;
};

Bounds Silhouette(const Image& image, int x0 = 0, int x1 = -1) {
  if (x1 < 0) x1 = image.width;
  Bounds b;
  for (int y = 0; y < image.height; ++y)
    for (int x = x0; x < x1; ++x)
      if (IsRobot(image, x, y)) {
        if (b.top < 0) b.top = y;
        b.bottom = y;
        b.left = std::min(b.left, x);
        b.right = std::max(b.right, x);
        ++b.count;
      }
  return b;
}

// A point fixed in a link, where the scene put it.
Eigen::Vector3d InScene(const Shot& shot, const char* link,
                        const Eigen::Vector3d& p_L = Eigen::Vector3d::Zero()) {
  robot::KinematicsData data(Nao());
  robot::ForwardKinematics(Nao(), shot.q, &data, shot.scene.X_WRoot);
  return robot::LinkPose(Nao(), data, link) * p_L;
}

Eigen::Vector2d Pixel(const Shot& shot, const Eigen::Vector3d& p_W) {
  return ProjectToPixel(shot.camera, kW, kH, shot.scene.bounds, p_W);
}

TEST(SceneTest, RobotStandsOnTheFloor) {
  auto scene = BuildScene(Nao(), Standing());
  ASSERT_TRUE(scene.ok());
  EXPECT_NEAR(scene->bounds.min().z(), 0.0, 1e-9);
  // The soles' boxes are the lowest primitives: NAO stands about 0.57 m tall with its head.
  EXPECT_NEAR(scene->bounds.max().z(), 0.57, 0.03);
}

TEST(SceneTest, BadPosturesAreRejectedNamingTheJoint) {
  Eigen::VectorXd q = Standing();
  q[*Nao().FindPosition("HeadPitch")] = std::nan("");
  auto nan = BuildScene(Nao(), q);
  ASSERT_FALSE(nan.ok());
  EXPECT_THAT(nan.error().ToString(), HasSubstr("HeadPitch"));
  q = Standing();
  q[*Nao().FindPosition("LElbowRoll")] = 0.5;
  auto out = BuildScene(Nao(), q);
  ASSERT_FALSE(out.ok());
  EXPECT_THAT(out.error().ToString(), HasSubstr("LElbowRoll: 0.5 is outside the joint limits"));
  EXPECT_FALSE(BuildScene(Nao(), Eigen::VectorXd::Zero(3)).ok());
  SceneOptions unknown;
  unknown.highlight_joints = {"Tail"};
  EXPECT_FALSE(BuildScene(Nao(), Standing(), unknown).ok());
}

TEST(RendererTest, FrontViewHeadAboveTorsoFeetOnTheFloor) {
  const Shot shot = Take(Standing(), View::kFront);
  const Bounds b = Silhouette(shot.image);
  ASSERT_GT(b.count, 1000);
  const Eigen::Vector2d head = Pixel(shot, InScene(shot, "Head", {0, 0, 0.053}));
  const Eigen::Vector2d torso = Pixel(shot, InScene(shot, "torso", {0, 0, 0.02}));
  EXPECT_LT(head.y(), torso.y() - 20) << "the head is above the torso";
  // Rows are not upside down: the head's pixel is the grey head, and the top of the
  // silhouette is above it.
  const std::uint8_t* h = shot.image.pixel(static_cast<int>(head.x()), static_cast<int>(head.y()));
  EXPECT_TRUE(IsRobot(shot.image, static_cast<int>(head.x()), static_cast<int>(head.y())));
  EXPECT_NEAR(h[0], h[2], 25) << "the head is neutral grey";
  EXPECT_LT(b.top, head.y());
  // The feet touch the floor: the lowest robot pixels are where z = 0 projects under the soles.
  const Eigen::Vector3d sole = InScene(shot, "l_sole");
  EXPECT_NEAR(sole.z(), 0.0, 1e-9);
  EXPECT_NEAR(b.bottom, Pixel(shot, sole + Eigen::Vector3d(0.11, 0, 0)).y(), 4.0);
  const Eigen::Vector2d foot = Pixel(shot, InScene(shot, "l_ankle", {0.03, 0.0, -0.038}));
  const std::uint8_t* f = shot.image.pixel(static_cast<int>(foot.x()), static_cast<int>(foot.y()));
  EXPECT_GT(f[0], f[2] + 40) << "the left foot is orange";
}

TEST(RendererTest, LeftArmColourIsWhereTheLeftArmIs) {
  const Shot shot = Take(Standing(), View::kFront);
  for (const char* side : {"LForeArm", "RForeArm"}) {
    const Eigen::Vector2d px = Pixel(shot, InScene(shot, side, {0.028, 0, 0}));
    const std::uint8_t* c = shot.image.pixel(static_cast<int>(px.x()), static_cast<int>(px.y()));
    if (side[0] == 'L') {
      EXPECT_GT(c[0], c[2] + 40) << "orange on the left arm";
      EXPECT_GT(px.x(), kW / 2.0) << "facing the camera, the robot's left is the image's right";
    } else {
      EXPECT_GT(c[2], c[0] + 40) << "blue on the right arm";
      EXPECT_LT(px.x(), kW / 2.0);
    }
  }
}

TEST(RendererTest, RaisingOneArmChangesTheSilhouetteOnThatSide) {
  Eigen::VectorXd raised = Standing();
  raised[*Nao().FindPosition("LShoulderPitch")] = -90 * kDeg;  // the left arm straight up
  const Shot down = Take(Standing(), View::kFront);
  const Shot up = Take(raised, View::kFront);
  // Compare with the same framing: use the standing shot's camera for both.
  RenderSettings settings;
  settings.width = kW;
  settings.height = kH;
  settings.floor = false;
  auto up_same = SharedRenderer().Render(up.scene, down.camera, settings);
  ASSERT_TRUE(up_same.ok());
  const Bounds right_before = Silhouette(down.image, kW / 2, kW),
               right_after = Silhouette(*up_same, kW / 2, kW);
  const Bounds left_before = Silhouette(down.image, 0, kW / 2),
               left_after = Silhouette(*up_same, 0, kW / 2);
  EXPECT_LT(right_after.top, right_before.top - 10) << "the raised arm reaches above the head";
  EXPECT_NEAR(left_after.top, left_before.top, 2) << "the other side did not change";
}

TEST(RendererTest, TwoThreadsRenderIdenticalImages) {
  const Eigen::VectorXd q = Standing();
  auto scene = BuildScene(Nao(), q);
  ASSERT_TRUE(scene.ok());
  const Camera camera = PresetCamera(View::kThreeQuarter, scene->bounds, 4.0 / 3.0);
  Image a, b;
  auto work = [&](Image* out) {
    auto r = Renderer::Create();
    ASSERT_TRUE(r.ok());
    auto image = (*r)->Render(*scene, camera, RenderSettings{});
    ASSERT_TRUE(image.ok());
    *out = std::move(*image);
  };
  std::thread t1(work, &a), t2(work, &b);
  t1.join();
  t2.join();
  ASSERT_EQ(a.rgb.size(), 640u * 480u * 3u);
  EXPECT_TRUE(a.rgb == b.rgb);
}

TEST(RendererTest, FloorGridAndShadowAreDrawn) {
  const Shot plain = Take(Standing(), View::kThreeQuarter, /*floor=*/false);
  const Shot floored = Take(Standing(), View::kThreeQuarter, /*floor=*/true);
  // Below the robot the floor differs from the bare background; somewhere it is darkened by
  // the shadow.
  int differing = 0, dark = 0;
  for (int y = kH * 3 / 4; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::uint8_t* a = plain.image.pixel(x, y);
      const std::uint8_t* b = floored.image.pixel(x, y);
      differing += std::abs(a[0] - b[0]) > 4 ? 1 : 0;
      dark += (b[0] < 170 && std::abs(b[0] - b[2]) < 12) ? 1 : 0;
    }
  EXPECT_GT(differing, kW * 10);
  EXPECT_GT(dark, 50);
}

TEST(RendererTest, AntialiasingSoftensEdgesOnly) {
  auto scene = BuildScene(Nao(), Standing());
  ASSERT_TRUE(scene.ok());
  const Camera camera = PresetCamera(View::kThreeQuarter, scene->bounds, 1.0);
  RenderSettings smooth, hard;
  smooth.width = hard.width = kW;
  smooth.height = hard.height = kH;
  hard.antialiasing = Antialiasing::kNone;
  auto a = SharedRenderer().Render(*scene, camera, smooth);
  auto b = SharedRenderer().Render(*scene, camera, hard);
  ASSERT_TRUE(a.ok() && b.ok());
  // Pixels that changed lie on edges: many of them, but few next to the robot's whole area.
  int changed = 0, robot = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::uint8_t *p = a->pixel(x, y), *q = b->pixel(x, y);
      changed += std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 24 ? 1 : 0;
      robot += IsRobot(*b, x, y) ? 1 : 0;
    }
  EXPECT_GT(changed, 150);
  EXPECT_LT(changed, robot / 3);
}

TEST(RendererTest, BadSettingsAreErrors) {
  auto scene = BuildScene(Nao(), Standing());
  ASSERT_TRUE(scene.ok());
  RenderSettings zero;
  zero.width = 0;
  auto r = SharedRenderer().Render(*scene, Camera{}, zero);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().ToString(), HasSubstr("size"));
  RenderSettings huge;
  huge.width = 5000;
  EXPECT_FALSE(SharedRenderer().Render(*scene, Camera{}, huge).ok());
}

// The picture as a server sends it: drawn, encoded as PNG and read back.
Image ThroughPng(const Eigen::VectorXd& q, PostureView view) {
  view.settings.floor = false;
  auto image = RenderPosture(SharedRenderer(), Nao(), q, view);
  EXPECT_TRUE(image.ok()) << image.error().ToString();
  auto png = EncodeImage(*image, ImageFormat::kPng);
  EXPECT_TRUE(png.ok());
  auto back = DecodeImage(*png);
  EXPECT_TRUE(back.ok());
  return *back;
}

TEST(FramingTest, TheRobotFillsMostOfThePictureHeight) {
  // A standing NAO is taller than wide: the height is the tight dimension. Its bounding box
  // fills all but kFrameMargin above and below; the silhouette, inside the box, a little less.
  for (View v : {View::kFront, View::kSide, View::kThreeQuarter}) {
    PostureView view;
    view.view = v;
    view.settings.width = view.settings.height = 400;
    const Image image = ThroughPng(Standing(), view);
    const Bounds b = Silhouette(image);
    const double share = static_cast<double>(b.bottom - b.top + 1) / image.height;
    EXPECT_GE(share, 0.80) << ViewName(v);
    EXPECT_LE(share, 1.0 - 2 * kFrameMargin + 0.01) << ViewName(v);
    // Centred: as much free above as below, and on either side.
    EXPECT_NEAR(b.top, image.height - 1 - b.bottom, 0.03 * image.height) << ViewName(v);
    EXPECT_NEAR(b.left, image.width - 1 - b.right, 0.08 * image.width) << ViewName(v);
  }
}

TEST(FramingTest, WideRobotsFillTheWidthOfATallPicture) {
  // Arms out to the sides in a picture taller than wide: the width is the tight dimension.
  Eigen::VectorXd spread = Standing();
  spread[*Nao().FindPosition("LShoulderPitch")] = 0.0;
  spread[*Nao().FindPosition("RShoulderPitch")] = 0.0;
  spread[*Nao().FindPosition("LShoulderRoll")] = 1.3;
  spread[*Nao().FindPosition("RShoulderRoll")] = -1.3;
  PostureView view;
  view.settings.width = 240;
  view.settings.height = 480;
  const Image image = ThroughPng(spread, view);
  const Bounds b = Silhouette(image);
  EXPECT_GE(static_cast<double>(b.right - b.left + 1) / image.width, 0.80);
}

TEST(FramingTest, PosturesFramedWithOneBoxShareTheirScale) {
  Eigen::VectorXd raised = Standing();
  raised[*Nao().FindPosition("LShoulderPitch")] = -90 * kDeg;  // the left arm straight up
  auto down = BuildScene(Nao(), Standing());
  auto up = BuildScene(Nao(), raised);
  ASSERT_TRUE(down.ok() && up.ok());
  PostureView view;
  view.settings.width = view.settings.height = 320;
  view.frame = down->bounds.merged(up->bounds);
  const Image a = ThroughPng(Standing(), view), b = ThroughPng(raised, view);
  // The same camera: the feet and the right arm's side are where they were, and the standing
  // robot is smaller than when framed alone (the raised arm needs room).
  const Bounds feet_a = Silhouette(a, 0, 160), feet_b = Silhouette(b, 0, 160);
  EXPECT_NEAR(feet_a.bottom, feet_b.bottom, 1);
  EXPECT_NEAR(feet_a.left, feet_b.left, 1);
  EXPECT_LT(Silhouette(b).top, Silhouette(a).top - 10);
  PostureView alone = view;
  alone.frame.reset();
  const Bounds own = Silhouette(ThroughPng(Standing(), alone)), shared = Silhouette(a);
  EXPECT_GT(own.bottom - own.top, shared.bottom - shared.top + 10);
}

// Pixels about as dark and neutral as the eyes.
int EyePixels(const Image& image) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      n += p[0] < 70 && p[1] < 70 && p[2] < 80 && std::abs(p[0] - p[2]) < 25 ? 1 : 0;
    }
  return n;
}

TEST(FaceTest, EyesAreOnTheFrontOfTheHeadAndTurnWithIt) {
  SceneOptions without;
  without.face = false;
  auto plain = BuildScene(Nao(), Standing(), without);
  auto faced = BuildScene(Nao(), Standing());
  ASSERT_TRUE(plain.ok() && faced.ok());
  ASSERT_EQ(faced->items.size(), plain->items.size() + 2) << "two eyes";
  Shot shot;
  shot.q = Standing();
  shot.scene = *faced;
  const Eigen::Vector3d head = InScene(shot, "Head", {0, 0, 0.053});
  for (std::size_t k : {faced->items.size() - 2, faced->items.size() - 1}) {
    const Eigen::Vector3d eye = faced->items[k].X_WS.block<3, 1>(0, 3).cast<double>();
    EXPECT_GT(eye.x(), head.x() + 0.04) << "in front: the robot faces +x";
    EXPECT_GT(eye.z(), head.z()) << "a little above the head's middle";
  }
  // Looking left (HeadYaw +90 degrees), the eyes are on the robot's left (+y).
  Eigen::VectorXd left = Standing();
  left[*Nao().FindPosition("HeadYaw")] = 90 * kDeg;
  auto turned = BuildScene(Nao(), left);
  ASSERT_TRUE(turned.ok());
  for (std::size_t k : {turned->items.size() - 2, turned->items.size() - 1})
    EXPECT_GT(turned->items[k].X_WS(1, 3), head.y() + 0.04);
  // Seen from the front the eyes show as dark pixels the robot without them lacks.
  PostureView front;
  front.settings.width = front.settings.height = 320;
  PostureView no_face = front;
  no_face.scene.face = false;
  EXPECT_GT(EyePixels(ThroughPng(Standing(), front)),
            EyePixels(ThroughPng(Standing(), no_face)) + 30);
}

TEST(ImageIoTest, FormatsEncodeAndDecodeAtTheirSize) {
  const Shot shot = Take(Standing(), View::kFront, true);
  for (ImageFormat f : {ImageFormat::kPng, ImageFormat::kJpeg, ImageFormat::kWebp}) {
    auto bytes = EncodeImage(shot.image, f);
    ASSERT_TRUE(bytes.ok());
    auto back = DecodeImage(*bytes);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->width, kW);
    EXPECT_EQ(back->height, kH);
    // Lossy formats stay close; PNG is exact.
    const std::uint8_t* a = shot.image.pixel(kW / 2, kH / 3);
    const std::uint8_t* b = back->pixel(kW / 2, kH / 3);
    EXPECT_NEAR(a[0], b[0], f == ImageFormat::kPng ? 0 : 12);
  }
  EXPECT_EQ(FormatFromPath("x/y.JPG"), ImageFormat::kJpeg);
  EXPECT_FALSE(FormatFromPath("x/y.bmp"));
  EXPECT_FALSE(EncodeImage(Image{}, ImageFormat::kPng).ok());
}

TEST(PostureRenderTest, SheetHasThreeLabelledPanels) {
  PostureView view;
  view.sheet = true;
  view.settings.width = 900;
  view.settings.height = 300;
  view.caption = "element 7";
  auto image = RenderPosture(SharedRenderer(), Nao(), Standing(), view);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->width, 900);
  // Each third holds a robot.
  for (int p = 0; p < 3; ++p)
    EXPECT_GT(Silhouette(*image, p * 300 + 20, p * 300 + 280).count, 500) << p;
}

}  // namespace
}  // namespace odori::renders
