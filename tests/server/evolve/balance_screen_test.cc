#include "server/evolve/balance_screen.h"

#include <gtest/gtest.h>

#include "server/space/robot_pose.h"
#include "sim/balance/compensation.h"
#include "tests/server/space/test_space.h"

namespace odori::evolve {
namespace {

TEST(BalanceScreen, LearnedPosturesStandAndCompensationIsTriedBeforeRefusing) {
  space::DanceSpace s = space::testing::LearnedBundledSpace();
  const robot::RobotModel& model = space::testing::BundledCase().robot.model;
  auto screen = StaticBalanceScreen(s, model);
  ASSERT_TRUE(screen.ok()) << screen.error().ToString();
  for (const space::Posture& p : s.postures())
    EXPECT_TRUE((*screen)(p.elements)) << "learned posture " << p.id << " stands";

  // Both legs folded to their limits, hips far forward: the COM leaves the feet, and only
  // static compensation of the legs brings it back.
  const int legs = 2;
  const space::Limb& limb = s.limbs()[legs];
  std::vector<double> values;
  for (int j : limb.joints) {
    const space::JointDomain& d = s.joints()[static_cast<std::size_t>(j)];
    double v = 0.5 * (d.lower + d.upper);
    if (d.name.find("HipPitch") != std::string::npos) v = d.lower;
    if (d.name.find("KneePitch") != std::string::npos) v = d.lower;
    if (d.name.find("AnklePitch") != std::string::npos) v = d.upper;
    values.push_back(v);
  }
  const space::ElementId id = s.NextId();
  s.mutable_elements(legs).AppendLearned(id, values, 0, 0);
  session::Genome folded = s.postures().front().elements;
  folded[legs] = id;
  space::Posture posture;
  posture.elements = folded;
  auto q = space::ToConfiguration(s, model, s.PostureRobotValues(posture));
  ASSERT_TRUE(q.ok());
  auto feet = balance::FindFeet(model);
  ASSERT_TRUE(feet.ok());
  const balance::StaticResult as_is = balance::CompensateStatic(balance::LegIk(model, *feet), *q, 0.005);
  EXPECT_LT(as_is.margin_before, 0.0) << "folded, it would fall";
  EXPECT_EQ((*screen)(folded), as_is.balanced) << "the screen tries the compensation";

  // No posture keeps its COM half a metre inside its feet.
  auto strict = StaticBalanceScreen(s, model, 0.5);
  ASSERT_TRUE(strict.ok());
  for (const space::Posture& p : s.postures()) EXPECT_FALSE((*strict)(p.elements));
}

}  // namespace
}  // namespace odori::evolve
