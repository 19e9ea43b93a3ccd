#include "sim/robot/coupling_limits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "tests/sim/robot/test_robot.h"

namespace odori::robot {
namespace {

using ::testing::HasSubstr;
using testing::Nao;

constexpr double kDeg = std::numbers::pi / 180.0;

CouplingLimits NaoLimits() {
  auto l = CouplingLimits::LoadFile(std::string(ODORI_TEST_DATA_DIR) +
                                    "/robots/nao/coupling_limits.json");
  EXPECT_TRUE(l.ok()) << l.error().ToString();
  return *l;
}

TEST(CouplingLimitsTest, NaoTablesCoverHeadAndAnkles) {
  CouplingLimits limits = NaoLimits();
  ASSERT_EQ(limits.limits().size(), 3u);
  EXPECT_TRUE(limits.Validate(Nao()).ok());
  const CouplingLimit& head = limits.limits()[0];
  EXPECT_EQ(head.driver, "HeadYaw");
  EXPECT_EQ(head.driven, "HeadPitch");
  // At a table row exactly, and halfway between 0 and 27.85 degrees of yaw.
  auto [lo0, hi0] = head.RangeAt(0.0);
  EXPECT_NEAR(lo0, -0.671951, 1e-9);
  EXPECT_NEAR(hi0, 0.515047, 1e-9);
  auto [lo, hi] = head.RangeAt(0.486074 / 2);
  EXPECT_NEAR(lo, -0.671951, 1e-9);
  EXPECT_NEAR(hi, (0.515047 + 0.422021) / 2, 1e-9);
  // Held beyond the ends.
  EXPECT_EQ(head.RangeAt(-5.0), head.RangeAt(-2.086017));
}

TEST(CouplingLimitsTest, FlagsHeadPitchTooHighWhenTurnedFar) {
  const RobotModel& nao = Nao();
  CouplingLimits limits = NaoLimits();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  q[*nao.FindPosition("HeadYaw")] = 87.49 * kDeg;
  q[*nao.FindPosition("HeadPitch")] = 25 * kDeg;  // allowed there: up to 11.46 degrees
  auto v = limits.Check(nao, q);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].driven, "HeadPitch");
  EXPECT_NEAR(v[0].allowed_max, 0.200015, 1e-6);  // 87.49 deg is a hair past the table row
  EXPECT_THAT(v[0].ToString(), HasSubstr("HeadPitch"));
  q[*nao.FindPosition("HeadPitch")] = 10 * kDeg;
  EXPECT_TRUE(limits.Check(nao, q).empty());
}

TEST(CouplingLimitsTest, FlagsAnkleRollAtExtremePitch) {
  const RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  q[*nao.FindPosition("LAnklePitch")] = 0.9;
  q[*nao.FindPosition("LAnkleRoll")] = 0.3;
  auto v = NaoLimits().Check(nao, q);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].driven, "LAnkleRoll");
}

TEST(CouplingLimitsTest, ClampMovesTheDrivenJointOnly) {
  const RobotModel& nao = Nao();
  Eigen::VectorXd q = nao.ZeroConfiguration();
  const int yaw = *nao.FindPosition("HeadYaw"), pitch = *nao.FindPosition("HeadPitch");
  q[yaw] = 87.49 * kDeg;
  q[pitch] = 25 * kDeg;  // allowed up to 11.46 deg there
  const auto moved = NaoLimits().Clamp(nao, &q);
  ASSERT_EQ(moved.size(), 1u);
  EXPECT_EQ(moved[0].driven, "HeadPitch");
  EXPECT_NEAR(moved[0].driven_value, 25 * kDeg, 1e-12);
  EXPECT_NEAR(q[pitch], moved[0].allowed_max, 1e-12);
  EXPECT_NEAR(q[yaw], 87.49 * kDeg, 1e-12);
  EXPECT_TRUE(NaoLimits().Check(nao, q).empty());
  EXPECT_TRUE(NaoLimits().Clamp(nao, &q).empty());  // nothing left to move
}

TEST(CouplingLimitsTest, BadFilesNameTheField) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"{", "not valid JSON"},
      {R"({"format":"x"})", "format"},
      {R"({"format":"odori-coupling-limits","couplings":[{"driver":"HeadYaw","driven":"HeadPitch","rows":[[0,0,1]]}]})",
       "couplings[0].rows"},
      {R"({"format":"odori-coupling-limits","couplings":[{"driver":"HeadYaw","driven":"HeadPitch","rows":[[0,0,1],[0,0,1]]}]})",
       "increase"},
      {R"({"format":"odori-coupling-limits","couplings":[{"driver":"HeadYaw","driven":"HeadPitch","rows":[[0,1,0],[1,0,1]]}]})",
       "rows[0]"},
  };
  for (const Case& c : cases) {
    auto r = CouplingLimits::Parse(c.text, "limits.json");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_THAT(r.error().ToString(), HasSubstr("limits.json")) << c.text;
    EXPECT_THAT(r.error().ToString(), HasSubstr(c.expected)) << c.text;
  }
  auto unknown = CouplingLimits::Parse(
      R"({"format":"odori-coupling-limits","couplings":[{"driver":"Tail","driven":"HeadPitch","rows":[[0,0,1],[1,0,1]]}]})",
      "limits.json");
  ASSERT_TRUE(unknown.ok());
  auto v = unknown->Validate(Nao());
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.error().ToString(), HasSubstr("Tail"));
}

}  // namespace
}  // namespace odori::robot
